# dfmrac_machine_cv_lqr_lag with the margins of the loop the kernel closes: the sampled loop
# with the DOB of Eq. (32)-(34) and, in the scenarios run with it, the 0.41 ms power-stage
# lag (`margins: {loop: kernel}`, docs/tuning.md). Under the lag the design tuned without
# this check has 4 deg of phase margin (a closed-loop pair at 1417 rad/s, damping 0.05);
# this one has to keep 30 deg and 6 dB, with and without the lag.
# A few minutes on two cores.
name: dfmrac_machine_cv_lqr_lag_margins
description: dfmrac_machine_cv_lqr_lag with 30 deg and 6 dB of margin in the loop the kernel closes, with and without the lag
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
  margins: {gain_db: 6.0, phase_deg: 30.0, loop: kernel}
  positive_definite: true
  weight_growth:
    config: weight_drift
    set: {duration_s: 20.0}
    max_ratio: 2.0
optimiser: {method: least_squares, starts: 4, max_evaluations: 200, seed: 0}
