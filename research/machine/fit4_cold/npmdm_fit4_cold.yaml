# Issue 9, the 30-minute target from a cold start: npmdm_fit4's parameters, cells, fixed values
# and optimiser, but every free parameter starts at the centre of its bounds (linear: the mean,
# log: the geometric mean), nothing from an earlier fit, and the tolerance is 1e-3 (a real
# convergence test, not fit4's 1e-2 that stopped at its start). Budget 200 evaluations.
# Run:   npmdm calibrate research/machine/fit4_cold/npmdm_fit4_cold.yaml --jobs 2 --no-holdout
#   2026-12-18 17:30:53-17:55:04 UTC (24.2 min wall, 1857 s user CPU, 128 % of one core, load
#   0.9-3.6 with other jobs): converged (tolerance 1e-3) after 40 evaluations, 5-75 s wall each
#   (median 28 s; the RK4 substeps grow with sigma0), objective 0.0055120 (fit4 0.0062018).
#   Fitted: dv 338.1 / 348.2 (Tables 4-7, PI-SFC / old MRAC), 269.5 / 269.1 (Tables 8/9),
#   sigma0 2.88e6 N/m, sigma 0.611 nm, F_s 0.0244 N (< the fixed F_c 0.0462 N: outside the
#   Stribeck ordering, which these bounds did not enforce; with F_s = F_c the objective and every
#   hold-out group are the same to 3 digits: screen_fs_eq_fc.json). Train median / worst |log10|
#   0.046 / 0.198; hold-out (fit4_screen.py, screen.json): adaptive Tables 4-9 0.256 (4-7 0.186,
#   8/9 0.837), Tables 14-19 0.969. Condition number 4.05, every parameter identified.
# Overlay written by the run: npmdm_fit4_cold.overlay.yaml (a record, not a configs/machine model).
name: npmdm_fit4_cold
description: npmdm_fit4 from a cold start (every free parameter at the centre of its bounds), tolerance 1e-3
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 500.0}
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 500.0, only: [table08_09_sine_frequency_1mm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 500.0, only: [table08_09_sine_frequency_1mm]}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 1000000.0}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 3.1622776601683795e-10}
  plant.friction.static_N: {bounds: [0.02, 3.0], scale: log, initial: 0.2449489742783178}
fixed:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
experiments:
  - config: sine_sweep
    tables: [4, 5]
    controllers: [pi_sfc, old_mrac_machine]
  - config: table06_07_sine_frequency_100nm
    tables: [6, 7]
    controllers: [pi_sfc, old_mrac_machine]
  - config: table08_09_sine_frequency_1mm
    tables: [8, 9]
    controllers: [pi_sfc, old_mrac_machine]
objective:
  failed_penalty_log10: 3.0
optimiser:
  method: least_squares
  starts: 1
  max_evaluations: 200
  seed: 0
  fd_step: 0.03
  tolerance: 1.0e-3
identifiability:
  jacobian: true
  profile_points: 0
