# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:11:34.035012+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t1415.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t1415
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
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.04900805620700138
scores:
  fold: t1415
  adaptive:
    n: 16
    n_missing: 0
    median_abs_log10: 0.0868314980751696
    median_factor: 1.2213257060406573
    within_x1_5: 0.6875
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 8
    n_missing: 0
    median_abs_log10: 0.17153973629027708
    median_factor: 1.4843616872899954
    within_x1_5: 0.5
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 310376.7944570879
  sensor.noise_std_m: 6.52018115174389e-10
  plant.friction.static_N: 0.4955468382340643
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 288.03605500287347
  controller_defaults.old_mrac_machine.feedforward_offset.1: 292.4590972031797
  controller_defaults.new_mrac.feedforward_offset.0: -77.90252288294441
  controller_defaults.dfmrac.feedforward_offset.0: -65.04949557938662
  controller_defaults.mrac_un.feedforward_offset.0: -77.90252288294441
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -77.90252288294441
  controller_defaults.dfmrac_un.feedforward_offset.0: -65.04949557938662
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -65.04949557938662
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
