# Fitted by `npmdm calibrate configs/calibration/machine_cv_katg.yaml` (2026-12-24T04:40:09.195356+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_katg/folds/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_katg.t67
status: hypothesis
description: machine_cv plus the machine controllers' k_atg (the atan sign steepness of the friction features)
fitted_on:
  calibration: configs/calibration/machine_cv_katg.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.15666327630631172
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.26479084691762445
    median_factor: 1.8398857124148378
    within_x1_5: 0.25
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.11250340473146284
    median_factor: 1.295696855330994
    within_x1_5: 0.90625
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2936361.0572975315
  sensor.noise_std_m: 7.096210718603815e-10
  plant.friction.static_N: 0.8969785467618804
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 227.33439818262764
  controller_defaults.old_mrac_machine.feedforward_offset.1: 241.27470829494075
  controller_defaults.new_mrac.k_atg: 87434.08183925091
  controller_defaults.mrac_un.k_atg: 87434.08183925091
  controller_defaults.dfmrac.k_atg: 87434.08183925091
  controller_defaults.dfmrac_un.k_atg: 87434.08183925091
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
