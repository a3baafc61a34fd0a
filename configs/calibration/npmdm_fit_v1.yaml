# SUPERSEDED by npmdm_fit (F_c, F_s, sigma1 free; objective 0.0281). Kept as the first fit
# (12 evaluations, objective 0.482) that the README's honest outcome compares against.
# Issue 9: the machine protocol with the model extensions of the research notes
# (research/machine/FINDINGS.md §3, §7): a velocity feed-forward mismatch dv (NOT
# physics: an implementation-mismatch hypothesis, added to K~_f[1] of Eq. 31, not to B_mf),
# fitted separately for the PI-SFC and the old MRAC so that one can see whether both
# implementations agree; LuGre pre-sliding friction (Canudas de Wit et al., IEEE TAC 1995)
# with its bristle stiffness sigma0 free; and the sensor noise (Section 4.2 gives 1 nm; the
# machine's floor at <= 1 um is 0.43-0.6 nm RMSE, Tables 5 and 7).
# Fixed (not fitted): friction_model lugre; sigma1 = 1e3 N s/m (FINDINGS §4/§7 value; the
# 2 zeta sqrt(sigma0 m) rule cannot be written as a config value); sigma2 = the plant's
# viscous term (the default); F_s = 3 N instead of Table 10's 5 N, because with LuGre's true
# stiction and F_s = 5 N the stage cannot break away downwards within the saturation
# (-0.4 k_m k_r = -3.6 N) and the 1 mm runs stick (machine_candidates.yaml).
# Training cells: the PI-SFC and old MRAC columns of Tables 4-9 (protocol "machine",
# enforced in npmdm_cli/calibration/protocol.py); everything else is held out.
# Run:   npmdm calibrate configs/calibration/npmdm_fit_v1.yaml --jobs 2
# Check: npmdm calibrate configs/calibration/npmdm_fit_v1.yaml --check --jobs 2
name: npmdm_fit_v1
description: dv per baseline controller, LuGre sigma0 and sensor noise fitted to the PI-SFC / old MRAC cells
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 200.0}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 200.0}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 2.0e6}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 5.0e-10}
fixed:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 1000.0
  plant.friction.static_N: 3.0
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
  max_evaluations: 12
  seed: 0
  fd_step: 0.05
identifiability:
  jacobian: true
  profile_points: 0
