# Finishing step of npmdm_fit3 (configs/calibration/npmdm_fit3.yaml, the fit as it was run).
# Run 1 (npmdm_fit3.yaml: start = npmdm_fit's values, least_squares, 2 starts configured, budget
# 240) was interrupted (Ctrl-C) during its first start after 86 evaluations, best objective
# 0.00678787 (history: research/calibrations/npmdm_fit3.run1.calibration.json): at 25-117 s wall per
# full evaluation on the shared machine (load 5-6.7) the second start did not fit the time.
# An interrupted run keeps the best point but writes no overlay, Jacobian or hold-out, so this
# file (the same parameters, bounds, cells and fixed values; initial = run 1's best; budget 1)
# evaluates that point once and writes them under the same name:
#   npmdm calibrate configs/calibration/npmdm_fit3_finish.yaml --jobs 2
# The committed overlay (configs/machine/npmdm_fit3.yaml) has the keys of npmdm_fit3.yaml, so
#   npmdm calibrate configs/calibration/npmdm_fit3.yaml --check --jobs 2
# checks it.
name: npmdm_fit3
description: npmdm_fit with dv per test series and LuGre F_c, F_s lower bounds relaxed (sigma1 fixed)
protocol: machine
parameters:
  controller_defaults.pi_sfc.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 287.8165620338575}
  controller_defaults.old_mrac_machine.feedforward_offset.1: {bounds: [0.0, 1000.0], scale: linear, initial: 291.06604967033996}
  controller_defaults.pi_sfc.feedforward_offset.1@t67:
    {bounds: [0.0, 1000.0], scale: linear, initial: 5.576184589485382e-06, only: [table06_07_sine_frequency_100nm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t67:
    {bounds: [0.0, 1000.0], scale: linear, initial: 0.0025646715852547857, only: [table06_07_sine_frequency_100nm]}
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 267.0386076488442, only: [table08_09_sine_frequency_1mm]}
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
    {bounds: [0.0, 1000.0], scale: linear, initial: 266.6598297593271, only: [table08_09_sine_frequency_1mm]}
  plant.lugre.sigma0_N_per_m: {bounds: [1.0e5, 1.0e7], scale: log, initial: 2941307.328413924}
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 6.055469513257622e-10}
  plant.friction.coulomb_N: {bounds: [0.01, 2.5], scale: log, initial: 0.0462227339632268}
  plant.friction.static_N: {bounds: [0.02, 3.0], scale: log, initial: 0.062116235578938014}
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
  starts: 1
  max_evaluations: 1
  seed: 0
  fd_step: 0.03
identifiability:
  jacobian: true
  profile_points: 0
