# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:06:38.597138+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t89.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t89
status: hypothesis
description: machine_cv_h3 with one position feed-forward offset dp per adaptive law (new MRAC family,
  DFMRAC family)
fitted_on:
  calibration: configs/calibration/machine_cv_h3_law.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.054351569757019845
scores:
  fold: t89
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.19718596414078549
    median_factor: 1.574656985505969
    within_x1_5: 0.4375
  high_motion_adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.19718596414078549
    median_factor: 1.574656985505969
    within_x1_5: 0.4375
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.08491806894931372
    median_factor: 1.215956584886827
    within_x1_5: 1.0
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 356704.180759017
  sensor.noise_std_m: 6.956484290244577e-10
  plant.friction.static_N: 0.6774103914700963
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 302.86086859222803
  controller_defaults.old_mrac_machine.feedforward_offset.1: 320.92584824912774
  controller_defaults.new_mrac.feedforward_offset.0: -75.00447715345777
  controller_defaults.dfmrac.feedforward_offset.0: -69.83237892512375
  controller_defaults.mrac_un.feedforward_offset.0: -75.00447715345777
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -75.00447715345777
  controller_defaults.dfmrac_un.feedforward_offset.0: -69.83237892512375
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -69.83237892512375
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
