# Fitted by `npmdm calibrate configs/calibration/machine_cv_ref19.yaml` (2026-12-24T03:48:58.190797+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_ref19/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_ref19.t1617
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.13444477514081116
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4195199155938326
    median_factor: 2.6273620075641495
    within_x1_5: 0.16666666666666666
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.21990583988643203
    median_factor: 1.6592271286257818
    within_x1_5: 0.3333333333333333
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1559069.7295218576
  sensor.noise_std_m: 6.194296513520134e-10
  plant.friction.static_N: 1.3821543926439073
implementation:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
  controller_defaults.pi_sfc.integral_gain_scale: 0.5156626521703185
  controller_defaults.old_mrac_machine.integral_gain_scale: 0.4979652631685999
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
