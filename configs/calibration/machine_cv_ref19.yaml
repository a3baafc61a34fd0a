# Structural alternative (a): the baseline controllers (PI-SFC and the old MRAC) are the
# implementation of the earlier thesis [19] (Section 2.4: "implemented in a similar approach
# in [19]"): no feed-forward, u_n = -K~ x~ + k_p r (Eq. 12), and an integral gain of their own
# (k~_I of Eq. 17 times a fitted scale, one per preset), instead of machine_cv's velocity
# feed-forward offset dv. The old MRAC's reference model stays Eq. (66)'s (with the
# feed-forward): the control law and its reference model then disagree, as under dv.
# The hypothesis comes from the thesis's text, not from a table; it is scored, like the other
# alternatives, on the common folds t67 and t1617 (those no structure looked at).
# Otherwise as configs/calibration/machine_cv.yaml (LuGre with the exponential bristle update,
# sensor noise, protocol machine_all, one start and 24 evaluations per fold, the same training
# rows); no dv on any controller.
# looked_at: none (the hypothesis is from the text); its scores are read on the common folds.
name: machine_cv_ref19
description: machine_cv with the baselines of [19] (no feed-forward, own integral gain) instead of dv
protocol: machine_all
parameters:
  controller_defaults.pi_sfc.integral_gain_scale: {bounds: [0.1, 10.0], scale: log, initial: 1.0}
  controller_defaults.old_mrac_machine.integral_gain_scale: {bounds: [0.1, 10.0], scale: log, initial: 1.0}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log}
  plant.friction.static_N: {bounds: [0.0462227339632268, 3.0], scale: log}
fixed:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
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
  looked_at: []
  starts: 1
  max_evaluations: 24
  refit_all: false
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
overlay: ../machine/machine_cv_ref19.yaml
