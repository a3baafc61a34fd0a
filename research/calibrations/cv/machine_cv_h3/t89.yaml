# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:04:56.842902+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3/t89.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3.t89
status: hypothesis
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 with
  dp fitted)
fitted_on:
  calibration: configs/calibration/machine_cv_h3.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.05399266246769805
scores:
  fold: t89
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.24023928391727878
    median_factor: 1.7387585714395881
    within_x1_5: 0.328125
  high_motion_adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.24023928391727878
    median_factor: 1.7387585714395881
    within_x1_5: 0.328125
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.0687584702491877
    median_factor: 1.171543638774385
    within_x1_5: 1.0
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 281481.99590211106
  sensor.noise_std_m: 6.967248442371738e-10
  plant.friction.static_N: 1.1840014915915644
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 282.1935397809881
  controller_defaults.old_mrac_machine.feedforward_offset.1: 311.3782326685304
  controller_defaults.new_mrac.feedforward_offset.0: -75.23504872327932
  controller_defaults.mrac_un.feedforward_offset.0: -75.23504872327932
  controller_defaults.dfmrac.feedforward_offset.0: -75.23504872327932
  controller_defaults.dfmrac_un.feedforward_offset.0: -75.23504872327932
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
