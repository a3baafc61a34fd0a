# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-23T23:55:23.706419+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv_h3/folds/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3.t67
status: hypothesis
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 with
  dp fitted)
fitted_on:
  calibration: configs/calibration/machine_cv_h3.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.05297159478944337
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.07248087853043363
    median_factor: 1.1816282857112488
    within_x1_5: 0.9375
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.2207965159246807
    median_factor: 1.6626334585628062
    within_x1_5: 0.375
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 405789.2512854097
  sensor.noise_std_m: 6.872091434111961e-10
  plant.friction.static_N: 0.45855699995354876
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 247.33835647711436
  controller_defaults.old_mrac_machine.feedforward_offset.1: 270.49375853157153
  controller_defaults.new_mrac.feedforward_offset.0: -70.37951817977716
  controller_defaults.mrac_un.feedforward_offset.0: -70.37951817977716
  controller_defaults.dfmrac.feedforward_offset.0: -70.37951817977716
  controller_defaults.dfmrac_un.feedforward_offset.0: -70.37951817977716
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
