# ENSEMBLE chosen by cross-validation: the structures whose cross-validated adaptive median on
# the common folds (t67, t1617) is within 0.25 in |log10| of the best AND that have a fit on
# every fold: machine_cv_h3 (x1.19, adopted) and machine (its structure machine_cv: x2.06).
# The other alternatives within 0.25 (_gain, _katg, _ref19, _amp) were fitted on two folds
# only. The band low..high spans the structural choice (H3 or not); it is NOT calibrated to
# a coverage: the band that is, is the conformal band machine_cv_h3 carries
# (docs/machine-model.md, "Prediction bands a user can trust").
# Use: npmdm reproduce --model machine_cv_ensemble (no --check: there is no committed objective).
name: machine_cv_ensemble
status: ensemble
description: 'machine_cv_h3 and machine side by side: the band low..high of their predictions'
members: [machine_cv_h3, machine]
rule: 'cross-validated adaptive median on the common folds within 0.25 (|log10|) of the best,
  with a fit on every fold'
