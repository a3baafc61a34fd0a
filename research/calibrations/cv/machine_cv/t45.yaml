# Fitted by `npmdm calibrate configs/calibration/machine_cv.yaml` (2026-12-24T00:06:00.727285+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv/folds/t45.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv.t45
status: hypothesis
description: machine's structure (LuGre, noise, dv on the baseline controllers), cross-validated by experiment
  on every column
fitted_on:
  calibration: configs/calibration/machine_cv.yaml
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
objective: 0.13367750681110407
scores:
  fold: t45
  adaptive:
    n: 88
    n_missing: 0
    median_abs_log10: 0.3535087083707754
    median_factor: 2.2568812494953554
    within_x1_5: 0.19318181818181818
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 44
    n_missing: 0
    median_abs_log10: 0.09985254863496659
    median_factor: 1.258498054852707
    within_x1_5: 0.7954545454545454
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2929633.844181518
  sensor.noise_std_m: 6.40726247118737e-10
  plant.friction.static_N: 1.0780838384198823
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 223.38940683167795
  controller_defaults.old_mrac_machine.feedforward_offset.1: 232.7571570659194
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
