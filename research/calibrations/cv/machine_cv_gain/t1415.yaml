# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-24T04:30:07.166198+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_gain/folds/t1415.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_gain.t1415
status: hypothesis
description: machine_cv plus one adaptation-gain scale per law (new MRAC with MRAC-UN, DFMRAC with DFMRAC-UN)
fitted_on:
  calibration: configs/calibration/machine_cv_gain.yaml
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
objective: 0.1493458945707467
scores:
  fold: t1415
  adaptive:
    n: 16
    n_missing: 0
    median_abs_log10: 0.14242485484021572
    median_factor: 1.388113106540936
    within_x1_5: 0.5625
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 8
    n_missing: 0
    median_abs_log10: 0.12044075656839054
    median_factor: 1.3195952894204264
    within_x1_5: 0.625
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2271310.0505975783
  sensor.noise_std_m: 6.242017247512304e-10
  plant.friction.static_N: 1.0572298331498247
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 305.32043468770473
  controller_defaults.old_mrac_machine.feedforward_offset.1: 295.19137027242334
  controller_defaults.new_mrac.gain_scale: 1.1803539462507262
  controller_defaults.dfmrac.gain_scale: 2.4345302878361714
  controller_defaults.mrac_un.gain_scale: 1.1803539462507262
  controller_defaults.dfmrac_un.gain_scale: 2.4345302878361714
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
