# dfmrac_machine_cv_lqr made robust to the one unmodelled dynamic that cross-validation
# found plausible: alternative (f) (configs/calibration/machine_cv_amp.yaml) fitted a
# first-order lag of the power stage (Section 1.4: +-10 V -> +-3 A) of 75 us and 410 us with
# a force gain of 0.83 in its two fold fits. machine_cv_h3 has no lag. The design tuned on
# it alone (dfmrac_machine_cv_lqr) puts the DOB cutoff at 1846 rad/s; with the 410 us lag (a
# pole at 2440 rad/s) its double steps are 5x worse than Table 12's, and the same design
# with the cutoff at 1148 rad/s is not (docs/tuning.md). Here every scenario is run twice on
# machine_cv_h3: as the model is, and with that lag and gain (`set:`), training and
# held-out alike; the objective is their mean.
# About four minutes on two cores.
name: dfmrac_machine_cv_lqr_lag
description: dfmrac_machine_cv_lqr tuned and judged on machine_cv_h3 with and without a 0.41 ms power-stage lag
controller: dfmrac
parameters:
  gains.0: {bounds: [1.0, 1.0e3], scale: log}     # Gamma for x1 (Table 12: 10)
  gains.1: {bounds: [1.0, 1.0e3], scale: log}     # Gamma for x2 (10)
  gains.2: {bounds: [1.0e2, 1.0e5], scale: log}   # Gamma for the bias term (1000)
  omega.2: {bounds: [0.5, 0.99]}                  # its Omega_1 (0.8), Eq. (103)
  dob.cutoff_rad_s: {bounds: [2.0e2, 5.0e3], scale: log}  # Eq. (33) (1000 rad/s)
  design.q_lqr.0: {bounds: [1.0e6, 1.0e11], scale: log}  # q_1 on x1, Eq. (18) (Table 11: 1e8)
  design.q_lqr.2: {bounds: [1.0e11, 1.0e16], scale: log}  # q_3 on x_I (4e13)
training:
  - config: sine_sweep
    rows: [5, 8, 10]
    set: {duration_s: 6.0}
    models: [machine_cv_h3]
  - config: sine_sweep
    rows: [5, 8, 10]
    set: {duration_s: 6.0, plant.actuator.time_constant_s: 4.1e-4, plant.actuator.gain_scale: 0.83}
    models: [machine_cv_h3]
held_out:
  - config: table16_17_double_steps
    models: [machine_cv_h3]
  - config: table16_17_double_steps
    set: {plant.actuator.time_constant_s: 4.1e-4, plant.actuator.gain_scale: 0.83}
    models: [machine_cv_h3]
  - config: table18_19_velocity_sweep
    rows: [0, 8]
    models: [machine_cv_h3]
  - config: table18_19_velocity_sweep
    rows: [0, 8]
    set: {plant.actuator.time_constant_s: 4.1e-4, plant.actuator.gain_scale: 0.83}
    models: [machine_cv_h3]
objective: {rmse_weight: 1.0, max_error_weight: 1.0, aggregate: mean}
constraints:
  max_saturation_fraction: 0.02
  margins: {gain_db: 6.0, phase_deg: 30.0}
  positive_definite: true
  weight_growth:
    config: weight_drift
    set: {duration_s: 20.0}
    max_ratio: 2.0
optimiser: {method: least_squares, starts: 4, max_evaluations: 200, seed: 0}
