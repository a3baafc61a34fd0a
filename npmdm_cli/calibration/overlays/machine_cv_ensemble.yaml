# ENSEMBLE of the shipped models whose structure's cross-validated adaptive median on the
# common folds (t67, t1617) is within 0.25 in |log10| of the best: machine_cv_h3 (x1.19,
# adopted; refit on every machine table) and machine (its structure machine_cv: x2.06; the
# shipped fit is the earlier one, on the 108 baseline cells of Tables 4-9). The other
# structures within 0.25 (_h3_law x1.19, _gain x1.67, _amp x1.79, _katg x1.92, _ref19 x1.98)
# ship no model fitted on the catalogue, so they are not members. The band low..high spans
# the structural choice (H3 or not); it is NOT calibrated to a coverage: the band that is,
# is the conformal band machine_cv_h3 carries (docs/machine-model.md, "Prediction bands a
# user can trust").
# Use: npmdm reproduce --model machine_cv_ensemble (no --check: there is no committed objective).
name: machine_cv_ensemble
status: ensemble
description: 'machine_cv_h3 and machine side by side: the band low..high of their predictions'
members: [machine_cv_h3, machine]
rule: 'shipped models whose structure''s cross-validated adaptive median on the common folds
  is within 0.25 (|log10|) of the best'
