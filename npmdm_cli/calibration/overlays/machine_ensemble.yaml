# ENSEMBLE of the hold-out era (kept: configs/tune/dfmrac_robust.yaml and its figures in
# docs/tuning.md use it; the ensemble chosen by cross-validation is machine_cv_ensemble):
# the two machine models of before the cross-validation side by side, so that every
# predicted cell has a low and a high value (npmdm_cli/thesis/bands.py). The members were
# NOT chosen by cross-validation.
# Use: npmdm reproduce --model machine_ensemble (no --check: there is no committed objective).
name: machine_ensemble
status: ensemble
description: 'machine and machine_h3 side by side: the band low..high of their predictions'
members: [machine, machine_h3]
rule: 'the hold-out era''s model (machine) and its hypothesis H3, not chosen by
  cross-validation'
