# Fitted by `npmdm calibrate configs/calibration/machine_cv.yaml` (2026-12-24T00:06:01.754504+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv/folds/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv.t1819
status: hypothesis
description: machine's structure (LuGre, noise, dv on the baseline controllers), cross-validated by experiment
  on every column
fitted_on:
  calibration: configs/calibration/machine_cv.yaml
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
objective: 0.05526709863085336
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8723202188196354
    median_factor: 7.452812904262431
    within_x1_5: 0.0
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.8723202188196354
    median_factor: 7.452812904262431
    within_x1_5: 0.0
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.32790399681874205
    median_factor: 2.1276686611469984
    within_x1_5: 0.2777777777777778
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 485828.9167903662
  sensor.noise_std_m: 6.816887349230399e-10
  plant.friction.static_N: 1.080366359936479
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 342.19346914402144
  controller_defaults.old_mrac_machine.feedforward_offset.1: 348.8195926384415
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
