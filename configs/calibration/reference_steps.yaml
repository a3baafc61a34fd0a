# The step-reference unknowns of Section 5.2, fitted on the baseline columns only.
# Section 5.2 says only that the maximum velocity sets the transition time of its steps: the
# acceleration and jerk of the machine's generator, and how they change with v_max in the
# 1-5 mm/s sweep of Tables 18/19, are open (reference.scaling: a = a_ref (v/v_ref)^p_a,
# j = j_ref (v/v_ref)^p_j, v_ref = 1 mm/s), and so is the metric window (Eq. 35-36 define
# none). They are fitted here on top of the adopted machine model, whose values are fixed:
# - a_ref, j_ref (@steps): the limits at 1 mm/s, shared by every step test (Tables 16-19
#   all run at 1 mm/s; Table 18/19's first row is the same profile as Table 16/17's);
# - p_a, p_j (@t1819): the exponents of the velocity sweep;
# - the window's start (@t1819): Table 18/19's runs are evaluated from this time on.
# Training: the baseline columns (PI-SFC, old MRAC) of Tables 16-19 (protocol
# machine_baseline); every adaptive column is held out and predicted after the fit.
# A first run from today's law (a_ref 1e-3, j_ref 1.5e-3, p_a 2, p_j 3, window from 0 s; 50
# evaluations) stopped with p_j on a lower bound of 1.5; this one starts from its values with
# that bound at 0.6. The lower bounds keep every move inside the runs' fixed lengths (a law
# whose move outlasts its run is a config error). Result and reading: docs/machine-model.md,
# "Reference and measurement unknowns".
# Run: npmdm calibrate configs/calibration/reference_steps.yaml --jobs 2
name: reference_steps
description: the step references' limit law (a_ref, j_ref, exponents) and Table 18/19's metric window, fitted on the baseline columns of Tables 16-19 on top of the machine model
protocol: machine_baseline
parameters:
  reference.scaling.a_ref_m_s2@steps:
    bounds: [5.0e-4, 2.0e-2]
    scale: log
    initial: 1.635e-3
    only: [table18_19_velocity_sweep, table16_17_double_steps, table16_17_multi_step]
  reference.scaling.j_ref_m_s3@steps:
    bounds: [1.0e-3, 2.0e-1]
    scale: log
    initial: 1.757e-3
    only: [table18_19_velocity_sweep, table16_17_double_steps, table16_17_multi_step]
  reference.scaling.accel_exponent@t1819:
    {bounds: [0.6, 2.5], scale: linear, initial: 1.285, only: [table18_19_velocity_sweep]}
  reference.scaling.jerk_exponent@t1819:
    {bounds: [0.6, 4.0], scale: linear, initial: 1.5, only: [table18_19_velocity_sweep]}
  metrics.window_s.0@t1819:
    {bounds: [0.0, 0.99], scale: linear, initial: 0.0, only: [table18_19_velocity_sweep]}
# The adopted machine model (npmdm_cli/calibration/overlays/machine.yaml), held fixed; its
# Table 8/9 feed-forward offsets (@t89) apply to no experiment here.
fixed:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2830626.6020763544
  sensor.noise_std_m: 5.999307381854678e-10
  plant.friction.static_N: 0.047755985890951744
  controller_defaults.pi_sfc.feedforward_offset.1: 302.78813264304455
  controller_defaults.old_mrac_machine.feedforward_offset.1: 311.27615099367955
experiments:
  - config: table18_19_velocity_sweep
    tables: [18, 19]
    controllers: [pi_sfc, old_mrac_machine]
  - config: table16_17_double_steps
    tables: [16, 17]
    controllers: [old_mrac_machine]
    rows: ["10 μm", "1 mm"]
  - config: table16_17_multi_step
    tables: [16, 17]
    controllers: [old_mrac_machine]
    rows: [Multi-step]
objective:
  failed_penalty_log10: 3.0
optimiser:
  method: least_squares
  starts: 1
  max_evaluations: 40
  seed: 0
  fd_step: 0.03
  tolerance: 1.0e-3
identifiability:
  jacobian: true
  profile_points: 0
