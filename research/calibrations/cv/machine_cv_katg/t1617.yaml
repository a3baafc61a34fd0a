# Fitted by `npmdm calibrate configs/calibration/machine_cv_katg.yaml` (2026-12-24T04:51:00.015710+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_katg/folds/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_katg.t1617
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.14223225060168251
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4229847980975262
    median_factor: 2.6484074329937313
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.15923017028336756
    median_factor: 1.4428798559988565
    within_x1_5: 0.6666666666666666
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1556884.514972755
  sensor.noise_std_m: 7.385594492017757e-10
  plant.friction.static_N: 1.27012459910851
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 241.22150890763848
  controller_defaults.old_mrac_machine.feedforward_offset.1: 258.55817161774405
  controller_defaults.new_mrac.k_atg: 1302.14083537597
  controller_defaults.mrac_un.k_atg: 1302.14083537597
  controller_defaults.dfmrac.k_atg: 1302.14083537597
  controller_defaults.dfmrac_un.k_atg: 1302.14083537597
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
