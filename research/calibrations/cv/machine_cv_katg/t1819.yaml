# Fitted by `npmdm calibrate configs/calibration/machine_cv_katg.yaml` (2026-12-24T04:54:13.294561+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_katg/folds/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_katg.t1819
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
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
objective: 0.05516336653295516
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8841612654828508
    median_factor: 7.658809467712167
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8841612654828508
    median_factor: 7.658809467712167
    within_x1_5: 0.0
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.3291827589617459
    median_factor: 2.133942725865452
    within_x1_5: 0.2777777777777778
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 463030.4400974592
  sensor.noise_std_m: 6.789224543014265e-10
  plant.friction.static_N: 1.081362270284299
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 343.45889933556464
  controller_defaults.old_mrac_machine.feedforward_offset.1: 349.5922038476803
  controller_defaults.new_mrac.k_atg: 99701.50843490785
  controller_defaults.mrac_un.k_atg: 99701.50843490785
  controller_defaults.dfmrac.k_atg: 99701.50843490785
  controller_defaults.dfmrac_un.k_atg: 99701.50843490785
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
