# Fitted by `npmdm calibrate configs/calibration/machine_cv_ref19.yaml` (2026-12-24T03:44:46.580789+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_ref19/t45.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_ref19.t45
status: hypothesis
description: machine_cv with the baselines of [19] (no feed-forward, own integral gain) instead of dv
fitted_on:
  calibration: configs/calibration/machine_cv_ref19.yaml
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
objective: 0.1342583922637671
scores:
  fold: t45
  adaptive:
    n: 88
    n_missing: 0
    median_abs_log10: 0.31459652792445575
    median_factor: 2.063462249223694
    within_x1_5: 0.2159090909090909
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 44
    n_missing: 0
    median_abs_log10: 0.17391291390703123
    median_factor: 1.492495099767668
    within_x1_5: 0.5227272727272727
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2207522.2680043834
  sensor.noise_std_m: 6.130123260871189e-10
  plant.friction.static_N: 1.2284246920373425
implementation:
  controller_defaults.pi_sfc.feedforward: false
  controller_defaults.old_mrac_machine.feedforward: false
  controller_defaults.pi_sfc.integral_gain_scale: 0.5295613927955046
  controller_defaults.old_mrac_machine.integral_gain_scale: 0.49624283583203627
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
