# Fitted by `npmdm calibrate configs/calibration/machine_cv_ref19.yaml` (2026-12-24T03:50:00.918661+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_ref19/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_ref19.t1819
status: hypothesis
description: machine_cv with the baselines of [19] (no feed-forward, own integral gain) instead of dv
fitted_on:
  calibration: configs/calibration/machine_cv_ref19.yaml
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
objective: 0.0490292383160254
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.832800339609418
    median_factor: 6.804564570974868
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.832800339609418
    median_factor: 6.804564570974868
    within_x1_5: 0.0
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.2630380310480446
    median_factor: 1.8324748846657235
    within_x1_5: 0.3333333333333333
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 616800.1156635977
  sensor.noise_std_m: 6.251605079146475e-10
  plant.friction.static_N: 0.8874950550644185
implementation:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
  controller_defaults.pi_sfc.integral_gain_scale: 0.4060003148045154
  controller_defaults.old_mrac_machine.integral_gain_scale: 0.379030867802398
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
