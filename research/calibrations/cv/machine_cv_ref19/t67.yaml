# Fitted by `npmdm calibrate configs/calibration/machine_cv_ref19.yaml` (2026-12-24T03:45:50.238144+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_ref19/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_ref19.t67
status: hypothesis
description: machine_cv with the baselines of [19] (no feed-forward, own integral gain) instead of dv
fitted_on:
  calibration: configs/calibration/machine_cv_ref19.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.15869255405046787
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.27226125876272705
    median_factor: 1.871807826172819
    within_x1_5: 0.25
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.17980407154395264
    median_factor: 1.5128785714786512
    within_x1_5: 0.46875
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 3065458.6134819295
  sensor.noise_std_m: 7.133421902859499e-10
  plant.friction.static_N: 0.911537933654998
implementation:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
  controller_defaults.pi_sfc.integral_gain_scale: 0.5078596009288087
  controller_defaults.old_mrac_machine.integral_gain_scale: 0.4812073653287602
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
