# Record only (not a catalogue config): npmdm_fit4.yaml with tolerance 1e-3, run with
#   npmdm calibrate THIS --jobs 2 --budget 24 --no-holdout  (15:33-15:46 UTC, 13.0 min wall, 1073 s CPU, load 2.5-3.6)
# budget-capped after 24 evaluations, not converged; hold-out by research/machine/fit4_screen.py.
# Issue 9, the fourth machine fit npmdm_fit4: npmdm_fit3 with fewer, identified parameters, so
# that it converges inside the 30-minute budget, and with the Tables 6/7 series sharing the
# velocity feed-forward mismatch of Tables 4/5 (tested against the LuGre spring).
# What changed against npmdm_fit3 (README "The third fit", "What I noticed"; every reason
# below comes from fit3's TRAINING cells and Jacobian, none from a hold-out cell):
# 1. No dv@t67. fit3's two Tables-6/7 dv went to their lower bound 0 and were not identified
#    (+-213 u s/m, singular value 0.045 / 0.037): the LuGre pre-sliding spring and dv are two
#    explanations of the same omega^2 rise at 100 nm. Here Tables 6/7 get the plain key, the
#    Tables 4/5 value (one mismatch for the two series measured at 0.2 Hz and 100 nm - 2 Hz
#    is the README's proposal), so the spring must explain only what dv does not.
# 2. F_c fixed at fit3's 0.0462 N: not identified there (+-1.9 decades, right singular vector
#    0.99 on it); fixing it costs nothing in the objective and an optimiser dimension.
#    F_s stays free (identified to +-0.18 decades).
# 3. sigma1 fixed at 393 N s/m as in fit3 (unidentified in npmdm_fit, +-1.7 decades).
# 4. Start at fit3's values; tolerance 1e-2 (ftol/xtol of least_squares; the --check
#    tolerance is 1 % too), one start, budget 60: fit3 ran 86 evaluations at 1e-3 and was
#    still gaining ~1 % per iteration when stopped by hand after 36 min.
# Free: dv PI-SFC / old MRAC (Tables 4-7 and every experiment outside Tables 8/9), dv@t89
# PI-SFC / old MRAC, LuGre sigma0, noise sigma, F_s. dv is NOT physics: the controller-internal
# velocity-channel mismatch of README "Which candidate produces the machine's signatures".
# Training cells: the PI-SFC and old MRAC columns of Tables 4-9 (protocol "machine", enforced
# in npmdm_cli/calibration/protocol.py); everything else is held out.
# Run:   npmdm calibrate configs/calibration/npmdm_fit4.yaml --jobs 2
#   Run 2026-12-18 15:02:26-15:15:03 (12.6 min wall, 616 s CPU, load 2.4-6.8; 6.2-61 s wall per
#   evaluation, median 35 s): least_squares returned after its first Jacobian (8 evaluations,
#   no step taken): `tolerance` is also least_squares' gtol (optimise.py), and the scaled
#   gradient at the start was already below 1e-2. Objective 0.0062135 at the start (fit3's
#   values with the Tables 6/7 dv shared: fit3's own point is 0.0067879), best 0.0062018 (a
#   Jacobian probe, old MRAC dv +8.7). So this is fit3's optimum re-parameterised, stationary to
#   1e-2, not a new optimum found by moving.
# Check: npmdm calibrate configs/calibration/npmdm_fit4.yaml --check --jobs 2
name: npmdm_fit4_tol3
description: npmdm_fit3 with dv of Tables 6/7 shared with Tables 4/5, F_c fixed (7 free parameters)
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 287.8165620338575}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 291.06604967033996}
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 267.0386076488442, only: [table08_09_sine_frequency_1mm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 266.6598297593271, only: [table08_09_sine_frequency_1mm]}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 2941307.328413924}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 6.055469513257622e-10}
  plant.friction.static_N: {bounds: [0.02, 3.0], scale: log, initial: 0.062116235578938014}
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
  max_evaluations: 60
  seed: 0
  fd_step: 0.03
  tolerance: 1.0e-3
identifiability:
  jacobian: true
  profile_points: 0
overlay: /tmp/fit4/npmdm_fit4_tol3.overlay.yaml
