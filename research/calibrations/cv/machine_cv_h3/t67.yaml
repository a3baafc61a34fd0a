# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:01:46.369631+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3/t67.yaml; --check compares `objective` (1 %).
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
objective: 0.05297159478998551
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.07248087853600547
    median_factor: 1.1816282857264087
    within_x1_5: 0.9375
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.22079651588560012
    median_factor: 1.6626334584131919
    within_x1_5: 0.375
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 405789.25104487245
  sensor.noise_std_m: 6.872091434547135e-10
  plant.friction.static_N: 0.45855700026633656
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 247.33835647168522
  controller_defaults.old_mrac_machine.feedforward_offset.1: 270.4937585353925
  controller_defaults.new_mrac.feedforward_offset.0: -70.37951817408323
  controller_defaults.mrac_un.feedforward_offset.0: -70.37951817408323
  controller_defaults.dfmrac.feedforward_offset.0: -70.37951817408323
  controller_defaults.dfmrac_un.feedforward_offset.0: -70.37951817408323
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
