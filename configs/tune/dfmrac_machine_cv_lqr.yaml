# Tune DFMRAC (Eq. 103-104) together with the LQR weights of its design (Eq. 18-19) on the
# cross-validated machine model (npmdm models: machine_cv_h3), judged on scenarios the search
# never sees: dfmrac_machine_cv.yaml with two more parameters, the position weight q_1 and
# the integrator weight q_3 of Q (Table 11: 1e8 and 4e13). They change k~ of Eq. 16-17, and
# with it the reference model A_m of Eq. 42 and the feed-forward of Eq. 31. About a minute
# on two cores (docs/tuning.md). Baseline: the dfmrac preset with Table 11's weights.
name: dfmrac_machine_cv_lqr
description: DFMRAC gains, Omega_1, DOB cutoff and LQR weights q_1, q_3 tuned on sine sweeps, judged on steps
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
    rows: [5, 8, 10]          # 10 um, 500 um, 5 mm at 0.2 Hz
    set: {duration_s: 6.0}
    models: [machine_cv_h3]
held_out:
  - config: table16_17_double_steps   # 10 um and 1 mm double steps
    models: [machine_cv_h3]
  - config: table18_19_velocity_sweep
    rows: [0, 8]              # 10 mm at 1 and 5 mm/s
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
