# The thesis's own simulation, fitted by `npmdm calibrate configs/calibration/thesis_simulation.yaml`
# (2026-12-16T18:54:47+00:00). Use: npmdm reproduce --model thesis_simulation.
# --check compares `objective` (1 %).
name: thesis_simulation
status: thesis_simulation
description: 'The thesis''s Simulink model: noise level, k_atg, differentiator and DOB cutoffs fitted
  to Tables 2, 3, 13 and Figure 60'
fitted_on:
  calibration: configs/calibration/thesis_simulation.yaml
  protocol: thesis_simulation
  training:
  - 'table02_sine_sim: Tables 2 (old_mrac, new_mrac, dfmrac)'
  - 'table03_noise_sim: Tables 3 (old_mrac, new_mrac, dfmrac)'
  - 'table13_unknown_input_sim: Tables 13 (mrac_un, dfmrac_un)'
  - 'snr_dob_fig60: Tables fig60 (dfmrac)'
objective: 0.017312236479012585
scores:
  train:
    n: 20
    n_missing: 0
    median_abs_log10: 0.07876822192211362
    worst_abs_log10: 0.3755585955352294
    median_factor: 1.1988593146617423
    worst_factor: 2.374425761511374
    within_x1.25: 12
    within_x2: 19
  holdout:
    n: 474
    n_missing: 0
    median_abs_log10: 0.8586014536869446
    worst_abs_log10: 2.547943107320065
    median_factor: 7.221068315413464
    worst_factor: 353.13690574347584
    within_x1.25: 6
    within_x2: 35
  holdout_columns_of_training_tables:
    n: 0
    n_missing: 0
  holdout_tables:
    n: 474
    n_missing: 0
    median_abs_log10: 0.8586014536869446
    worst_abs_log10: 2.547943107320065
    median_factor: 7.221068315413464
    worst_factor: 353.13690574347584
    within_x1.25: 6
    within_x2: 35
plant:
  sensor.noise_std_m: 3.8162951177780385e-09
  plant.k_atg: 109.02307918421238
implementation:
  estimator.cutoff_hz: 1971.0387072064516
  dob.cutoff_rad_s: 459.4792032372229
only:
  sensor.noise_std_m:
  - table03_noise_sim
  - table13_unknown_input_sim
  - snr_dob_fig60
  dob.cutoff_rad_s:
  - snr_dob_fig60
fitted_under:
  dob.kind:
  - none
  - classical
  - snr
  sensor.noise_std_m:
  - 0.0
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
