# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T04:59:12.956314+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t45.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t45
status: hypothesis
description: machine_cv_h3 with one position feed-forward offset dp per adaptive law (new MRAC family,
  DFMRAC family)
fitted_on:
  calibration: configs/calibration/machine_cv_h3_law.yaml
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
objective: 0.05374886022290523
scores:
  fold: t45
  adaptive:
    n: 88
    n_missing: 0
    median_abs_log10: 0.14263372591735232
    median_factor: 1.3887808709832306
    within_x1_5: 0.6022727272727273
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 44
    n_missing: 0
    median_abs_log10: 0.03728733999883767
    median_factor: 1.089650794877127
    within_x1_5: 0.9090909090909091
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 425545.98144780303
  sensor.noise_std_m: 7.210074141688436e-10
  plant.friction.static_N: 0.41966504316620074
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 286.71430101762616
  controller_defaults.old_mrac_machine.feedforward_offset.1: 302.5547214329788
  controller_defaults.new_mrac.feedforward_offset.0: -78.0494169151851
  controller_defaults.dfmrac.feedforward_offset.0: -66.02043803272619
  controller_defaults.mrac_un.feedforward_offset.0: -78.0494169151851
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -78.0494169151851
  controller_defaults.dfmrac_un.feedforward_offset.0: -66.02043803272619
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -66.02043803272619
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
