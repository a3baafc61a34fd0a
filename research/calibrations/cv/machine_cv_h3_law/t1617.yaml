# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:14:14.213837+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_h3_law/folds/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law.t1617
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.049176332169854856
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.193752870025405
    median_factor: 1.5622584055810338
    within_x1_5: 0.3333333333333333
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.11286121206642413
    median_factor: 1.2967647963027804
    within_x1_5: 1.0
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 376140.873394505
  sensor.noise_std_m: 6.938711953185255e-10
  plant.friction.static_N: 0.4663369073146692
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 290.20344051791596
  controller_defaults.old_mrac_machine.feedforward_offset.1: 308.75381371699814
  controller_defaults.new_mrac.feedforward_offset.0: -78.26984813872905
  controller_defaults.dfmrac.feedforward_offset.0: -64.67363987145042
  controller_defaults.mrac_un.feedforward_offset.0: -78.26984813872905
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -78.26984813872905
  controller_defaults.dfmrac_un.feedforward_offset.0: -64.67363987145042
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -64.67363987145042
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
