# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:13:30.562192+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3/t1819.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3.t1819
status: hypothesis
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 with
  dp fitted)
fitted_on:
  calibration: configs/calibration/machine_cv_h3.yaml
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
objective: 0.02560683529065275
scores:
  fold: t1819
  adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.3060010436764667
    median_factor: 2.02302404031049
    within_x1_5: 0.4861111111111111
  high_motion_adaptive:
    n: 72
    n_missing: 0
    median_abs_log10: 0.3060010436764667
    median_factor: 2.02302404031049
    within_x1_5: 0.4861111111111111
  baseline:
    n: 36
    n_missing: 0
    median_abs_log10: 0.3245636764505736
    median_factor: 2.1113667426482343
    within_x1_5: 0.2777777777777778
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 308211.0286396471
  sensor.noise_std_m: 6.820741810491006e-10
  plant.friction.static_N: 0.5551640480510448
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 337.5289902389941
  controller_defaults.old_mrac_machine.feedforward_offset.1: 348.34742522511294
  controller_defaults.new_mrac.feedforward_offset.0: -50.92261617582366
  controller_defaults.mrac_un.feedforward_offset.0: -50.92261617582366
  controller_defaults.dfmrac.feedforward_offset.0: -50.92261617582366
  controller_defaults.dfmrac_un.feedforward_offset.0: -50.92261617582366
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
