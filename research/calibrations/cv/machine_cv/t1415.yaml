# Fitted by `npmdm calibrate configs/calibration/machine_cv.yaml` (2026-12-24T00:06:01.342480+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv/folds/t1415.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv.t1415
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
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.14617926697686387
scores:
  fold: t1415
  adaptive:
    n: 16
    n_missing: 0
    median_abs_log10: 0.16460647679956436
    median_factor: 1.4608528655999857
    within_x1_5: 0.5
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 8
    n_missing: 0
    median_abs_log10: 0.16062245735496442
    median_factor: 1.4475129485831832
    within_x1_5: 0.625
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2620082.1092473464
  sensor.noise_std_m: 6.154901376805527e-10
  plant.friction.static_N: 1.0348844854358377
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 224.92354473744788
  controller_defaults.old_mrac_machine.feedforward_offset.1: 229.11383024535922
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
