# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:15:46.638159+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t1819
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
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
objective: 0.024974671689435932
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.2934363342860649
    median_factor: 1.9653338499232036
    within_x1_5: 0.4444444444444444
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.2934363342860649
    median_factor: 1.9653338499232036
    within_x1_5: 0.4444444444444444
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.3414223162839809
    median_factor: 2.1949382980209133
    within_x1_5: 0.2777777777777778
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 382523.1593809204
  sensor.noise_std_m: 6.807511343666635e-10
  plant.friction.static_N: 0.46400446364514486
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 365.6684762063171
  controller_defaults.old_mrac_machine.feedforward_offset.1: 360.4457520787618
  controller_defaults.new_mrac.feedforward_offset.0: -67.1016967491682
  controller_defaults.dfmrac.feedforward_offset.0: -41.97779872879107
  controller_defaults.mrac_un.feedforward_offset.0: -67.1016967491682
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -67.1016967491682
  controller_defaults.dfmrac_un.feedforward_offset.0: -41.97779872879107
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -41.97779872879107
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
