# Fitted by `npmdm calibrate configs/calibration/machine_cv_katg.yaml` (2026-12-24T04:46:15.893973+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_katg/folds/t1415.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_katg.t1415
status: hypothesis
description: machine_cv plus the machine controllers' k_atg (the atan sign steepness of the friction features)
fitted_on:
  calibration: configs/calibration/machine_cv_katg.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.14618659977129408
scores:
  fold: t1415
  adaptive:
    n: 16
    n_missing: 0
    median_abs_log10: 0.17118196213185813
    median_factor: 1.483139365598147
    within_x1_5: 0.5
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 8
    n_missing: 0
    median_abs_log10: 0.16417838265445575
    median_factor: 1.459413578528936
    within_x1_5: 0.5
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2379964.610601116
  sensor.noise_std_m: 6.15804103708267e-10
  plant.friction.static_N: 1.0358523527723853
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 224.96673452916878
  controller_defaults.old_mrac_machine.feedforward_offset.1: 229.14899442252946
  controller_defaults.new_mrac.k_atg: 10.690674615306815
  controller_defaults.mrac_un.k_atg: 10.690674615306815
  controller_defaults.dfmrac.k_atg: 10.690674615306815
  controller_defaults.dfmrac_un.k_atg: 10.690674615306815
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
