# Fitted by `npmdm calibrate configs/calibration/machine_cv_ref19.yaml` (2026-12-24T03:46:42.497294+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_ref19/t89.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_ref19.t89
status: hypothesis
description: machine_cv with the baselines of [19] (no feed-forward, own integral gain) instead of dv
fitted_on:
  calibration: configs/calibration/machine_cv_ref19.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.12967978046588371
scores:
  fold: t89
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.4885086765198384
    median_factor: 3.079701868481322
    within_x1_5: 0.125
  high_motion_adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.4885086765198384
    median_factor: 3.079701868481322
    within_x1_5: 0.125
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.09841794510102293
    median_factor: 1.2543477210325245
    within_x1_5: 0.875
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1416853.711071323
  sensor.noise_std_m: 5.977759616966101e-10
  plant.friction.static_N: 1.9253809129258255
implementation:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
  controller_defaults.pi_sfc.integral_gain_scale: 0.5469969809205409
  controller_defaults.old_mrac_machine.integral_gain_scale: 0.507359444042791
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
