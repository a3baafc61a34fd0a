# Fitted by `npmdm calibrate configs/calibration/machine_cv.yaml` (2026-12-24T00:06:01.127235+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv/folds/t89.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv.t89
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
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.14091488393787652
scores:
  fold: t89
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.5106824586703731
    median_factor: 3.2410255794618354
    within_x1_5: 0.125
  high_motion_adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.5106824586703731
    median_factor: 3.2410255794618354
    within_x1_5: 0.125
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.14058216036623494
    median_factor: 1.3822358742571625
    within_x1_5: 0.71875
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1215211.3339155356
  sensor.noise_std_m: 6.656711017320444e-10
  plant.friction.static_N: 2.16757939164589
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 360.00349987823
  controller_defaults.old_mrac_machine.feedforward_offset.1: 337.643509255798
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
