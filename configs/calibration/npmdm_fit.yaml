# Issue 9, the machine fit npmdm_fit (second version; the first is npmdm_fit_v1.yaml):
# research/machine/FINDINGS.md §3, §7, with the LuGre friction levels F_c, F_s and the
# bristle damping sigma1 free as well.
# Why: in npmdm_fit four training cells (the 5 mm row of Tables 4/5) stick: LuGre holds the
# stage until the applied force exceeds g(0) = F_s, and at the top of the 5 mm sine the
# weight-compensation spring (299 N/m, Table 10) adds 1.5 N, so F_s = 3 N + 1.5 N exceeds the
# saturation's downward force -0.4 k_m k_r = -3.6 N. Those four cells (|log10| 3.4-3.5) made
# 0.45 of npmdm_fit_v1's objective 0.48, so the optimiser saw little else.
# Fitted 2026-12-16 as npmdm_fit2 (this file under another name): 24 evaluations, converged
# (least_squares ftol), objective 0.0281; committed as npmdm_fit (research/calibrations/npmdm_fit.calibration.json).
# Plausible bounds (written here, issue 9 item 6):
# * F_c in [0.5, 2.5] N, F_s in [1, 3] N: Table 10 gives 2.5 / 5 N, but for the thesis's
#   atan sign (Section 1.4.2, k_atg = 100 s/m) the force at the machine's velocities
#   (< 1.3 cm/s) is (2/pi) atan(100 v) F <= 0.6 F; LuGre applies the whole g(v) from
#   breakaway on, so the same effective friction needs lower levels. F_s + 1.5 N must stay
#   below 3.6 N for the 5 mm row to move.
# * sigma1 in [1e2, 1e4] N s/m: 2 zeta sqrt(sigma0 m) with zeta 0.02-2 for sigma0 ~ 2e6 N/m,
#   m = 1.7 kg (Canudas de Wit et al. 1995 Sec. 3 give zeta-type bounds for passivity).
# * dv in [0, 1000] u s/m (NOT physics: the controller-internal velocity-channel mismatch of
#   FINDINGS §3, c = dv / k_I), sigma0 in [1e5, 1e7] N/m, noise sigma in [0.1, 1] nm (Section
#   4.2 gives 1 nm; the machine's floor at <= 1 um is 0.43-0.6 nm RMSE, Tables 5 and 7).
# Fixed: friction_model lugre; sigma2 = the plant's viscous term (the default).
# Training cells: the PI-SFC and old MRAC columns of Tables 4-9 (protocol "machine",
# enforced in npmdm_cli/calibration/protocol.py); everything else is held out.
# Run:   npmdm calibrate configs/calibration/npmdm_fit.yaml --jobs 2
# Check: npmdm calibrate configs/calibration/npmdm_fit.yaml --check --jobs 2 (CI)
name: npmdm_fit
description: npmdm_fit with the LuGre levels F_c, F_s and the bristle damping sigma1 free
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 197.7}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 197.3}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 2.3e6}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 5.57e-10}
  plant.lugre.sigma1_N_s_per_m: {bounds: [1.0e2, 1.0e4], scale: log, initial: 1000.0}
  plant.friction.coulomb_N: {bounds: [0.5, 2.5], scale: linear, initial: 1.0}
  plant.friction.static_N: {bounds: [1.0, 3.0], scale: linear, initial: 1.5}
fixed:
  plant.friction_model: lugre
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
  max_evaluations: 64
  seed: 0
  fd_step: 0.05
identifiability:
  jacobian: true
  profile_points: 0
