# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-24T04:32:59.508025+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_gain/folds/t1617.yaml; --check compares `objective` (1 %).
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
objective: 0.14621963980453073
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4240848779237122
    median_factor: 2.655124425182565
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.14442266236526474
    median_factor: 1.3945133055002656
    within_x1_5: 0.6666666666666666
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1467987.6386949213
  sensor.noise_std_m: 6.601715839143618e-10
  plant.friction.static_N: 1.305927558744627
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 315.0922899837089
  controller_defaults.old_mrac_machine.feedforward_offset.1: 321.097468281261
  controller_defaults.new_mrac.gain_scale: 1.066144612991143
  controller_defaults.dfmrac.gain_scale: 2.8270500527058764
  controller_defaults.mrac_un.gain_scale: 1.066144612991143
  controller_defaults.dfmrac_un.gain_scale: 2.8270500527058764
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
