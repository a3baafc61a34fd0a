# Structural alternative (e'): H3 with one fitted dp PER LAW: dp_new for new MRAC, MRAC-UN
# and the reduced new MRAC; dp_df for DFMRAC, DFMRAC-UN and the reduced DFMRAC. Formed after
# the adopted machine_cv_h3 (one dp shared by both laws) failed the two DFMRAC-vs-new-MRAC
# claims at 1 mm (Tables 8/9: DFMRAC -8 % / -23 % against the published 22 % / 41 % less
# max error / RMSE): a dp per law is the one way this structure can give the laws different
# errors. It looked at what H3 looked at (t45, t89, t1415, t1819; the claims are on t89),
# so only t67 and t1617 score it, as H3.
# The adopted model's structure (`machine`: LuGre friction with the exponential bristle
# update, sensor noise, a velocity feed-forward offset dv on the baseline controllers) judged
# by cross-validation by experiment: each of the six experiment groups (Tables 4/5, 6/7, 8/9,
# 14/15, 16/17, 18/19) is fitted on the other five, on every column (baseline and adaptive),
# and predicted. Differences from configs/calibration/machine.yaml, none chosen by a score:
# - protocol machine_all: every column of every machine table may train (a fold never
#   trains on its own tables);
# - no per-series dv@t89: a value fitted on Tables 8/9 alone has nothing to fit it when that
#   fold is held out (the cross-validation refuses such a key);
# - one start per fold from the centre of the bounds, 24 evaluations per fold: a budget the
#   2-core machine can afford for six folds (docs/machine-model.md, "Cross-validation"),
#   and training on a subset of each sweep's rows (below);
# - refit_all: true: after the folds, one fit on every fold is the model (the overlay);
#   the fold fits are its parameter sets (folds/<fold>.yaml).
# looked_at: the placement of dv on the baseline controllers only was chosen after reading
# the adaptive columns of Tables 4/5 and 8/9 (docs/machine-model.md), so those two folds
# are left out of this structure's scores.
# Run:   npmdm calibrate configs/calibration/machine_cv_h3_law.yaml --jobs 2
# dp applies to every preset of the new laws, the reduced ones (Fig. 42, 57) included: they
# run the same implementation with fewer features. (The first fit listed only the four full
# presets; the reduced ones were added, with the fitted value, after the reduced-controllers
# claim showed them without dp. No training cell has a reduced controller, so the fit and
# its objective are unchanged.)
name: machine_cv_h3_law
description: machine_cv_h3 with one position feed-forward offset dp per adaptive law (new MRAC family, DFMRAC family)
protocol: machine_all
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log}
  plant.friction.static_N: {bounds: [0.0462227339632268, 3.0], scale: log}
  controller_defaults.new_mrac.feedforward_offset.0: {bounds: [-100.0, 0.0], scale: linear, initial: -50.0, also: [controller_defaults.mrac_un.feedforward_offset.0, controller_defaults.new_mrac_reduced.feedforward_offset.0]}
  controller_defaults.dfmrac.feedforward_offset.0: {bounds: [-100.0, 0.0], scale: linear, initial: -50.0, also: [controller_defaults.dfmrac_un.feedforward_offset.0, controller_defaults.dfmrac_reduced.feedforward_offset.0]}
fixed:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
experiments:
  # Training rows: a subset of each sweep (the fold predicted is always every cell of its
  # tables). Chosen by spacing alone, before any fit: 4 of the 11 amplitudes of Tables 4/5,
  # 4 of the 8 frequencies of Tables 6/7 and 8/9, 5 of the 9 speeds of Tables 18/19,
  # everything of Tables 14-17. It halves an evaluation (1.5 k simulated seconds, not 2.9 k).
  - {config: sine_sweep, tables: [4, 5], rows: ['0.05', '5', '500', '5000'], controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]}
  - {config: table06_07_sine_frequency_100nm, tables: [6, 7], rows: ['0.5', '1', '1.5', '2'], controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]}
  - {config: table08_09_sine_frequency_1mm, tables: [8, 9], rows: ['0.5', '1', '1.5', '2'], controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]}
  - {config: table14_15_sine_amplitudes, tables: [14, 15], controllers: [old_mrac_machine, new_mrac, dfmrac]}
  - {config: table16_17_double_steps, tables: [16, 17], rows: ['10 μm', '1 mm'], controllers: [old_mrac_machine, new_mrac, dfmrac]}
  - {config: table16_17_multi_step, tables: [16, 17], rows: [Multi-step], controllers: [old_mrac_machine, new_mrac, dfmrac]}
  - {config: table18_19_velocity_sweep, tables: [18, 19], rows: ['1', '2', '3', '4', '5'], controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]}
cross_validation:
  looked_at: [t45, t89, t1415, t1819]
  starts: 1
  max_evaluations: 24
  refit_all: true
objective:
  failed_penalty_log10: 3.0
optimiser:
  method: least_squares
  starts: 1
  max_evaluations: 40
  seed: 0
  fd_step: 0.03
  tolerance: 1.0e-3
identifiability:
  jacobian: true
  profile_points: 0
overlay: ../../research/calibrations/cv/machine_cv_h3_law/machine_cv_h3_law.yaml
