# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:02:25.693195+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t67
status: hypothesis
description: machine_cv_h3 with one position feed-forward offset dp per adaptive law (new MRAC family,
  DFMRAC family)
fitted_on:
  calibration: configs/calibration/machine_cv_h3_law.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.05190855676774474
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.07248123649132263
    median_factor: 1.181629259651521
    within_x1_5: 0.9375
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.22087465060705902
    median_factor: 1.662932612775948
    within_x1_5: 0.375
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 406542.4166244325
  sensor.noise_std_m: 6.871506918422164e-10
  plant.friction.static_N: 0.45625376658305766
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 247.34035545735222
  controller_defaults.old_mrac_machine.feedforward_offset.1: 270.47325663479086
  controller_defaults.new_mrac.feedforward_offset.0: -76.43846764972949
  controller_defaults.dfmrac.feedforward_offset.0: -63.72714945633121
  controller_defaults.mrac_un.feedforward_offset.0: -76.43846764972949
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -76.43846764972949
  controller_defaults.dfmrac_un.feedforward_offset.0: -63.72714945633121
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -63.72714945633121
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
