# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-23T23:47:46.142442+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv_gain/folds/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_gain.t1617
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.1462196398031935
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4240848779466238
    median_factor: 2.6551244253226387
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.14442266236572515
    median_factor: 1.394513305501744
    within_x1_5: 0.6666666666666666
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1467987.6386803426
  sensor.noise_std_m: 6.601715839272717e-10
  plant.friction.static_N: 1.3059275588471702
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 315.0922899860018
  controller_defaults.old_mrac_machine.feedforward_offset.1: 321.0974682517166
  controller_defaults.new_mrac.gain_scale: 1.066144613190078
  controller_defaults.dfmrac.gain_scale: 2.8270500528091365
  controller_defaults.mrac_un.gain_scale: 1.066144613190078
  controller_defaults.dfmrac_un.gain_scale: 2.8270500528091365
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
