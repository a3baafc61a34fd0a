# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:00:10.622192+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3/t45.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3.t45
status: hypothesis
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 with
  dp fitted)
fitted_on:
  calibration: configs/calibration/machine_cv_h3.yaml
  protocol: machine_all
  training:
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.05382632422558347
scores:
  fold: t45
  adaptive:
    n: 88
    n_missing: 0
    median_abs_log10: 0.13504333504176957
    median_factor: 1.364719305064626
    within_x1_5: 0.6022727272727273
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 44
    n_missing: 0
    median_abs_log10: 0.05831392376366326
    median_factor: 1.1437047472422628
    within_x1_5: 0.8636363636363636
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 332220.2814019251
  sensor.noise_std_m: 7.373944781039928e-10
  plant.friction.static_N: 0.4563207916270845
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 263.2751560058028
  controller_defaults.old_mrac_machine.feedforward_offset.1: 289.26996375297307
  controller_defaults.new_mrac.feedforward_offset.0: -75.2860161433013
  controller_defaults.mrac_un.feedforward_offset.0: -75.2860161433013
  controller_defaults.dfmrac.feedforward_offset.0: -75.2860161433013
  controller_defaults.dfmrac_un.feedforward_offset.0: -75.2860161433013
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
