# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-24T04:36:50.309185+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_gain/folds/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_gain.t1819
status: hypothesis
description: machine_cv plus one adaptation-gain scale per law (new MRAC with MRAC-UN, DFMRAC with DFMRAC-UN)
fitted_on:
  calibration: configs/calibration/machine_cv_gain.yaml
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
objective: 0.051846137328282506
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8423608599994359
    median_factor: 6.95602060832346
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8423608599994359
    median_factor: 6.95602060832346
    within_x1_5: 0.0
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.34176245439963704
    median_factor: 2.1966580403721885
    within_x1_5: 0.2777777777777778
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 519577.1063112631
  sensor.noise_std_m: 6.277514008957621e-10
  plant.friction.static_N: 1.221870218008673
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 373.1815347940548
  controller_defaults.old_mrac_machine.feedforward_offset.1: 363.8068394781369
  controller_defaults.new_mrac.gain_scale: 0.7619316001598255
  controller_defaults.dfmrac.gain_scale: 4.715874477733263
  controller_defaults.mrac_un.gain_scale: 0.7619316001598255
  controller_defaults.dfmrac_un.gain_scale: 4.715874477733263
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
