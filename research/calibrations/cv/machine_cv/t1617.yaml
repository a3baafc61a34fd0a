# Fitted by `npmdm calibrate configs/calibration/machine_cv.yaml` (2026-12-24T00:06:01.567767+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv/folds/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv.t1617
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.1416685384220698
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4204365986828406
    median_factor: 2.6329135446581193
    within_x1_5: 0.08333333333333333
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.1623655541692542
    median_factor: 1.4533344029187663
    within_x1_5: 0.6666666666666666
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1693778.3219220687
  sensor.noise_std_m: 7.384813921635181e-10
  plant.friction.static_N: 1.2692745458354189
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 240.3516115015935
  controller_defaults.old_mrac_machine.feedforward_offset.1: 257.3853797882288
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
