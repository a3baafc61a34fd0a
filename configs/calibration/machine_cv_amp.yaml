# Structural alternative (f): the machine's set-up (Section 1.4: the DS2102 D/A card drives
# the plunger coil through a power amplifier that converts +-10 V to +-3 A) adds an actuator
# the thesis models as ideal: a first-order amplifier/coil lag tau_a and a force-gain error
# (plant.actuator: tau_a di/dt = u - i, F = gain_scale k_m k_r i). Both fitted, on top of
# machine_cv's structure. The hypothesis comes from the set-up's description, not from a
# table; it inherits machine_cv's looked-at folds (t45, t89, the dv placement) and is
# compared on the common folds t67 and t1617 with the other alternatives.
# The single-run probe (docs/machine-model.md, "Candidate explanations") found a 1 ms lag
# and a 0.9 gain absorbed by the DOB and the integrator on PI-SFC; this fits them on every
# column instead.
# Otherwise as configs/calibration/machine_cv.yaml.
# Run:   npmdm calibrate configs/calibration/machine_cv_amp.yaml --jobs 2 --fold t67 --fold t1617
name: machine_cv_amp
description: machine_cv plus a fitted amplifier/coil lag and force-gain error (Section 1.4's power stage)
protocol: machine_all
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log}
  plant.friction.static_N: {bounds: [0.0462227339632268, 3.0], scale: log}
  plant.actuator.time_constant_s: {bounds: [1.0e-5, 3.0e-3], scale: log}
  plant.actuator.gain_scale: {bounds: [0.5, 1.5], scale: linear, initial: 1.0}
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
  looked_at: [t45, t89]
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
overlay: ../machine/machine_cv_amp.yaml
