# Issue 9, the third machine fit npmdm_fit3 (npmdm_fit.yaml is the second; it stays as CI's check).
# What is new against npmdm_fit (research/machine/FINDINGS.md §3, §7):
# 1. A velocity feed-forward mismatch dv per TEST SERIES and per baseline controller. Tables 4/5
#    (c = 1.45-1.51e-4 s^2) and Tables 8/9 (c = 1.30-1.35e-4 s^2) were measured on different
#    days, Tables 6/7 on a third series. dv is NOT physics: the controller-internal velocity-
#    channel mismatch of FINDINGS §3 (c = dv / k_I). The plain key (no `only`) is the Tables 4/5
#    value and is what every hold-out experiment outside the three series gets (Tables 14-19:
#    their measuring day is not known; 4/5 is the largest training series, 44 of 108 cells);
#    the tagged keys PATH@t67 / PATH@t89 replace it in Tables 6/7 and 8/9 only.
#    PI-SFC and old MRAC keep separate values (npmdm_fit: 213 / 211, they agreed within the
#    +-25 spread): the extra keys cost little (an evaluation re-runs only the runs a changed
#    key touches, run_matrix reuses the rest by content key), and the fit tests the agreement.
# 2. LuGre friction levels with RELAXED lower bounds. npmdm_fit pushed F_c and F_s to their
#    lower bounds 0.5 / 1.0 N, so those bounds, not the data, set them (training worst 0.48:
#    the max errors at 100 um-1 mm, 0.2-0.25 Hz, LuGre's reversal peaks too large). The old
#    bounds' argument: the thesis's atan sign (Eq. 3, k_atg = 100 s/m) applies
#    (2/pi) atan(100 v) <= 0.6 of F "at the machine's velocities" (< 1.3 cm/s). That holds at
#    the fastest runs only: at 100 um, 0.2 Hz the peak velocity is 1.26e-4 m/s, where the
#    thesis's own friction model applies (2/pi) atan(0.0126) = 0.8 % of F_c = 0.02 N (0.04 N
#    of F_s = 5 N). So F_c down to 0.01 N and F_s down to 0.02 N are as consistent with the
#    thesis's model as the old bounds were: F_c in [0.01, 2.5] N, F_s in [0.02, 3] N, log
#    scale (the upper bounds as before: F_s + 1.5 N spring force < 3.6 N saturation at 5 mm).
# 3. sigma1 FIXED at npmdm_fit's 393 N s/m: it was not identified there (+-1.7 decades,
#    Jacobian singular value 0.006 of 1.14); freeing it again would only cost evaluations.
# Other bounds as npmdm_fit: sigma0 in [1e5, 1e7] N/m, noise sigma in [0.1, 1] nm, dv [0, 1000].
# Start: npmdm_fit's values (research/calibrations/npmdm_fit.calibration.json).
# Training cells: the PI-SFC and old MRAC columns of Tables 4-9 (protocol "machine", enforced
# in npmdm_cli/calibration/protocol.py); everything else is held out.
# Run:   npmdm calibrate configs/calibration/npmdm_fit3.yaml --jobs 2
#   Run 2026-12-18 12:09-12:45 (load 2-6.7, 1.7-117 s wall per evaluation): interrupted by
#   Ctrl-C after 86 evaluations inside the first start (objective 0.0281 -> 0.00679, still
#   falling ~1 % per iteration; history in research/calibrations/npmdm_fit3.run1.calibration.json). The second
#   start never ran. npmdm_fit3_finish.yaml (initial = that best point, budget 1) wrote the
#   overlay, the Jacobian and the hold-out (research/calibrations/npmdm_fit3.calibration.json).
# Check: npmdm calibrate configs/calibration/npmdm_fit3.yaml --check --jobs 2
name: npmdm_fit3
description: npmdm_fit with dv per test series and LuGre F_c, F_s lower bounds relaxed (sigma1 fixed)
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 213.13}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 211.12}
  controller_defaults.pi_sfc.feedforward_offset.1@t67:
    {bounds: [0.0, 1000.0], scale: linear, initial: 213.13, only: [table06_07_sine_frequency_100nm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t67:
    {bounds: [0.0, 1000.0], scale: linear, initial: 211.12, only: [table06_07_sine_frequency_100nm]}
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 213.13, only: [table08_09_sine_frequency_1mm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 211.12, only: [table08_09_sine_frequency_1mm]}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 2.361e6}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 7.371e-10}
  plant.friction.coulomb_N: {bounds: [0.01, 2.5], scale: log, initial: 0.534}
  plant.friction.static_N: {bounds: [0.02, 3.0], scale: log, initial: 1.031}
fixed:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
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
  starts: 2
  max_evaluations: 240
  seed: 0
  fd_step: 0.03
identifiability:
  jacobian: true
  profile_points: 0
