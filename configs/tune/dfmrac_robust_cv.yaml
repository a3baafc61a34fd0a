# Robust tuning over the adopted and the cross-validated machine models (npmdm models:
# machine and machine_cv_h3): dfmrac_machine.yaml on both, scored by the worse of the two,
# so that the tuned DFMRAC is not tuned to one model's quirks. Baseline: Table 12's Gamma
# and Omega_1 (docs/tuning.md).
name: dfmrac_robust_cv
description: DFMRAC gains, Omega_1 and DOB cutoff tuned on sine sweeps, judged on steps
controller: dfmrac
parameters:
  gains.0: {bounds: [1.0, 1.0e3], scale: log}     # Gamma for x1 (Table 12: 10)
  gains.1: {bounds: [1.0, 1.0e3], scale: log}     # Gamma for x2 (10)
  gains.2: {bounds: [1.0e2, 1.0e5], scale: log}   # Gamma for the bias term (1000)
  omega.2: {bounds: [0.5, 0.99]}                  # its Omega_1 (0.8), Eq. (103)
  dob.cutoff_rad_s: {bounds: [2.0e2, 5.0e3], scale: log}  # Eq. (33) (1000 rad/s)
training:
  - config: sine_sweep
    rows: [5, 8, 10]          # 10 um, 500 um, 5 mm at 0.2 Hz
    set: {duration_s: 6.0}
    models: [machine, machine_cv_h3]
held_out:
  - config: table16_17_double_steps   # 10 um and 1 mm double steps
    models: [machine, machine_cv_h3]
  - config: table18_19_velocity_sweep
    rows: [0, 8]              # 10 mm at 1 and 5 mm/s
    models: [machine, machine_cv_h3]
objective: {rmse_weight: 1.0, max_error_weight: 1.0, aggregate: worst}
constraints:
  max_saturation_fraction: 0.02
  margins: {gain_db: 6.0, phase_deg: 30.0}
  positive_definite: true
  weight_growth:
    config: weight_drift
    set: {duration_s: 20.0}
    max_ratio: 2.0
optimiser: {method: least_squares, starts: 4, max_evaluations: 200, seed: 0}
