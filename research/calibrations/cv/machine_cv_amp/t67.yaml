# Fitted by `npmdm calibrate configs/calibration/machine_cv_amp.yaml` (2026-12-24T02:18:42.106652+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_amp/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_amp.t67
status: hypothesis
description: machine_cv plus a fitted amplifier/coil lag and force-gain error (Section 1.4's power stage)
fitted_on:
  calibration: configs/calibration/machine_cv_amp.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.15926909505932296
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.23522944127824857
    median_factor: 1.7188162118013384
    within_x1_5: 0.328125
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.16590606386295836
    median_factor: 1.4652308831746512
    within_x1_5: 0.5625
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2199257.8922963054
  sensor.noise_std_m: 6.494703659607919e-10
  plant.friction.static_N: 0.7629344043503903
  plant.actuator.time_constant_s: 7.454316072601379e-05
  plant.actuator.gain_scale: 0.8312810693944175
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 236.19365375553957
  controller_defaults.old_mrac_machine.feedforward_offset.1: 249.17059665252876
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
