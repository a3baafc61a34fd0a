# Fitted by `npmdm calibrate configs/calibration/machine_cv_gain.yaml` (2026-12-24T04:26:51.186573+00:00).
# Use: npmdm run CONFIG --model /tmp/cv/machine_cv_gain/folds/t67.yaml; --check compares `objective` (1 %).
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
objective: 0.15483694265201572
scores:
  fold: t67
  adaptive:
    n: 64
    n_missing: 0
    median_abs_log10: 0.21560007390559707
    median_factor: 1.6428581777088744
    within_x1_5: 0.375
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 32
    n_missing: 0
    median_abs_log10: 0.18585563795719046
    median_factor: 1.5341069518520851
    within_x1_5: 0.4375
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2578667.0657870118
  sensor.noise_std_m: 6.448240250140454e-10
  plant.friction.static_N: 1.1603403061391109
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 230.25202138993768
  controller_defaults.old_mrac_machine.feedforward_offset.1: 242.7699304693693
  controller_defaults.new_mrac.gain_scale: 1.4655443784857123
  controller_defaults.dfmrac.gain_scale: 3.926331199289922
  controller_defaults.mrac_un.gain_scale: 1.4655443784857123
  controller_defaults.dfmrac_un.gain_scale: 3.926331199289922
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
