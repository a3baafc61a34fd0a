# Fitted by `npmdm calibrate configs/calibration/machine_today.yaml` (2026-12-16T16:39:10.699157+00:00).
# Use: npmdm reproduce --model machine_today; --check compares `objective` (1 %).
name: machine_today
calibration: configs/calibration/machine_today.yaml
protocol: machine
objective: 0.9495270385497041
summary:
  train:
    n: 108
    n_missing: 0
    median_abs_log10: 0.5332940145458198
    worst_abs_log10: 2.0374247677199055
    median_factor: 3.414239752143177
    worst_factor: 108.99956574699783
    within_x1.25: 14
    within_x2: 45
  holdout:
    n: 366
    n_missing: 0
    median_abs_log10: 0.3934990313762882
    worst_abs_log10: 2.264778908191342
    median_factor: 2.4745659422079127
    worst_factor: 183.98351347747587
    within_x1.25: 32
    within_x2: 150
  holdout_columns_of_training_tables:
    n: 216
    n_missing: 0
    median_abs_log10: 0.2696348730466439
    worst_abs_log10: 1.8898993085885127
    median_factor: 1.8605222711071567
    worst_factor: 77.60671641749778
    within_x1.25: 23
    within_x2: 128
  holdout_tables:
    n: 150
    n_missing: 0
    median_abs_log10: 0.9269951957456545
    worst_abs_log10: 2.264778908191342
    median_factor: 8.45269494564616
    worst_factor: 183.98351347747587
    within_x1.25: 9
    within_x2: 22
set:
  sensor.noise_std_m: 9.989727697181627e-10
  dob.cutoff_rad_s: 101.28155805973631
  plant.k_atg: 283.3055355446056
