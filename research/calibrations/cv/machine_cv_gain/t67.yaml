# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-23T23:38:36.521167+00:00).
# Use: npmdm run CONFIG --model /work/cvruns/machine_cv_gain/folds/t67.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_gain.t67
status: hypothesis
description: machine_cv plus one adaptation-gain scale per law (new MRAC with MRAC-UN, DFMRAC with DFMRAC-UN)
fitted_on:
  calibration: configs/calibration/machine_cv_gain.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.15483694265130232
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.21560007391758723
    median_factor: 1.642858177754231
    within_x1_5: 0.375
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.18585563791057563
    median_factor: 1.5341069516874224
    within_x1_5: 0.4375
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2578667.0658489875
  sensor.noise_std_m: 6.448240250337367e-10
  plant.friction.static_N: 1.1603403060876705
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 230.25202131512253
  controller_defaults.old_mrac_machine.feedforward_offset.1: 242.76993048563742
  controller_defaults.new_mrac.gain_scale: 1.4655443782470396
  controller_defaults.dfmrac.gain_scale: 3.926331198818023
  controller_defaults.mrac_un.gain_scale: 1.4655443782470396
  controller_defaults.dfmrac_un.gain_scale: 3.926331198818023
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
