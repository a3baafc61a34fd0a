# Fitted by `npmdm calibrate configs/calibration/machine_cv_amp.yaml` (2026-12-24T02:20:36.371905+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_amp/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_amp.t1617
status: hypothesis
description: machine_cv plus a fitted amplifier/coil lag and force-gain error (Section 1.4's power stage)
fitted_on:
  calibration: configs/calibration/machine_cv_amp.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.14917961572564717
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.4141277580324171
    median_factor: 2.5949426138252747
    within_x1_5: 0.08333333333333333
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.14415714154499734
    median_factor: 1.3936609825583426
    within_x1_5: 0.6666666666666666
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 1336612.6809536233
  sensor.noise_std_m: 6.525334747651886e-10
  plant.friction.static_N: 0.9291396543656917
  plant.actuator.time_constant_s: 0.00041001360524971475
  plant.actuator.gain_scale: 0.8292823522740418
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 306.16369927169376
  controller_defaults.old_mrac_machine.feedforward_offset.1: 312.2349877741619
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
