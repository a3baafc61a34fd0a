# The adopted machine model `machine` (fitted as npmdm_fit5, the fifth machine fit): npmdm_fit4's 7 free parameters, cells, fixed values
# and protocol, with three changes, none taken from a hold-out cell:
# 1. A cold start: every free parameter at the centre of its bounds (linear: the mean; log:
#    the geometric mean), nothing from an earlier fit. (F_c and sigma1 stay fixed at fit3's
#    values, as in fit4: neither is identified by the training cells.)
# 2. plant.lugre.integrator: exponential (README "LuGre: exponential bristle update"): the
#    bristle state is advanced exactly at a frozen velocity, so its sliding rate no longer
#    sets ~100 RK4 substeps per sample at 1 mm, 2 Hz; one evaluation 2.5 s instead of 22 s.
#    At fit4's values it moves the objective by +0.55 % (research/machine/lugre2/).
# 3. F_s >= F_c (lower bound = the fixed F_c): the Stribeck ordering of Eq. 3. A cold start of
#    fit4 with the RK4 (research/machine/fit4_cold/) went to F_s = 0.024 N < F_c, which
#    the bounds allowed; at F_s = F_c its objective and hold-out are the same to 3 digits.
# Tolerance 1e-3 (ftol, xtol and gtol of least_squares; fit4 used 1e-2, which stopped at its
# start). Eight starts (the centre, then 7 from a seeded Latin hypercube over the bounds), the
# budget of 400 evaluations shared between them: a single start from the centre converged in
# 32 evaluations (1.9 min) to a local optimum (objective 0.0119: sigma0 = 1.3e5 N/m, F_s =
# 0.64 N unidentified), twice fit4's objective; the best start is kept, by the training
# objective alone.
# The earlier fits (npmdm_fit ... npmdm_fit4) are in git history: research/calibration-history.md.
# Run:   npmdm calibrate configs/calibration/machine.yaml --jobs 2
# Check: npmdm calibrate configs/calibration/machine.yaml --check --jobs 2
name: machine
description: LuGre friction (exponential bristle update), sensor noise and a feed-forward offset of the baseline controllers, fitted to Tables 4-9's baseline columns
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
  plant.friction.static_N: {bounds: [0.0462227339632268, 3.0], scale: log, initial: 0.3723817958623654}
fixed:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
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
  starts: 8
  max_evaluations: 400
  seed: 0
  fd_step: 0.03
  tolerance: 1.0e-3
identifiability:
  jacobian: true
  profile_points: 0
overlay: ../machine/machine.yaml
