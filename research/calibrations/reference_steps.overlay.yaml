# Fitted by `npmdm calibrate configs/calibration/reference_steps.yaml` (2026-12-23T23:01:05.073040+00:00).
# Use: npmdm run CONFIG --model /tmp/ref_b_cal/reference_steps/reference_steps.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: reference_steps
status: hypothesis
description: the step references' limit law (a_ref, j_ref, exponents) and Table 18/19's metric window,
  fitted on the baseline columns of Tables 16-19 on top of the machine model
fitted_on:
  calibration: configs/calibration/reference_steps.yaml
  protocol: machine_baseline
  training:
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine)'
objective: 0.0214387098737553
scores:
  train:
    n: 42
    n_missing: 0
    median_abs_log10: 0.10950435305483747
    worst_abs_log10: 0.26702480331474104
    median_factor: 1.2867801507217245
    worst_factor: 1.84937423694776
    within_x1.25: 18
    within_x2: 42
  holdout:
    n: 316
    n_missing: 0
    median_abs_log10: 0.4133555797488281
    worst_abs_log10: 1.6355889096534042
    median_factor: 2.5903328890305066
    worst_factor: 43.210461990415006
    within_x1.25: 36
    within_x2: 131
  holdout_columns_of_training_tables:
    n: 316
    n_missing: 0
    median_abs_log10: 0.4133555797488281
    worst_abs_log10: 1.6355889096534042
    median_factor: 2.5903328890305066
    worst_factor: 43.210461990415006
    within_x1.25: 36
    within_x2: 131
  holdout_tables:
    n: 0
    n_missing: 0
  per_table:
    '18':
      holdout:
        n: 36
        n_missing: 0
        median_abs_log10: 1.2374298727515116
        worst_abs_log10: 1.3847022309793975
        median_factor: 17.2754700413413
        worst_factor: 24.249468880019048
        within_x1.25: 0
        within_x2: 0
      train:
        n: 18
        n_missing: 0
        median_abs_log10: 0.07128573070645569
        worst_abs_log10: 0.21876307163633954
        median_factor: 1.178380998101559
        worst_factor: 1.654866908296216
        within_x1.25: 11
        within_x2: 18
    '19':
      holdout:
        n: 36
        n_missing: 0
        median_abs_log10: 1.409762069164663
        worst_abs_log10: 1.6355889096534042
        median_factor: 25.68987961707569
        worst_factor: 43.210461990415006
        within_x1.25: 0
        within_x2: 0
      train:
        n: 18
        n_missing: 0
        median_abs_log10: 0.14849388119081786
        worst_abs_log10: 0.26264671589369104
        median_factor: 1.4076473957674576
        worst_factor: 1.8308245016565552
        within_x1.25: 5
        within_x2: 18
    '16':
      holdout:
        n: 6
        n_missing: 0
        median_abs_log10: 0.46553606624619837
        worst_abs_log10: 0.709700896484956
        median_factor: 2.9210303288536603
        worst_factor: 5.125082921665601
        within_x1.25: 0
        within_x2: 0
      train:
        n: 3
        n_missing: 0
        median_abs_log10: 0.05627243906932977
        worst_abs_log10: 0.20498311908053196
        median_factor: 1.1383411593937183
        worst_factor: 1.6031830741479904
        within_x1.25: 2
        within_x2: 3
    '17':
      holdout:
        n: 6
        n_missing: 0
        median_abs_log10: 0.6375115148592538
        worst_abs_log10: 0.9369639968261262
        median_factor: 4.340217711208045
        worst_factor: 8.648962155860755
        within_x1.25: 1
        within_x2: 2
      train:
        n: 3
        n_missing: 0
        median_abs_log10: 0.22818349301887325
        worst_abs_log10: 0.26702480331474104
        median_factor: 1.6911553078548223
        worst_factor: 1.84937423694776
        within_x1.25: 0
        within_x2: 3
    '4':
      holdout:
        n: 44
        n_missing: 0
        median_abs_log10: 0.24649792947576166
        worst_abs_log10: 0.7826847761213637
        median_factor: 1.7639973544962333
        worst_factor: 6.0629610206183555
        within_x1.25: 9
        within_x2: 29
    '5':
      holdout:
        n: 44
        n_missing: 0
        median_abs_log10: 0.16579628480080133
        worst_abs_log10: 1.379726688558352
        median_factor: 1.4648605553189646
        worst_factor: 23.973237535730995
        within_x1.25: 8
        within_x2: 36
    '6':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.19173863780790856
        worst_abs_log10: 0.4105447402233138
        median_factor: 1.5550295196791044
        worst_factor: 2.5736218805896365
        within_x1.25: 4
        within_x2: 27
    '7':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.1950667160247217
        worst_abs_log10: 0.4129968669752171
        median_factor: 1.5669917718361417
        worst_factor: 2.5881942437071133
        within_x1.25: 6
        within_x2: 23
    '8':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.6536230222525778
        worst_abs_log10: 0.8615993764549453
        median_factor: 4.504255549071989
        worst_factor: 7.271087592012057
        within_x1.25: 1
        within_x2: 4
    '9':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.8251373283545568
        worst_abs_log10: 0.9031899720868571
        median_factor: 6.685552881642035
        worst_factor: 8.001842005541537
        within_x1.25: 0
        within_x2: 0
    '14':
      holdout:
        n: 8
        n_missing: 0
        median_abs_log10: 0.10212256757726845
        worst_abs_log10: 0.5714433715466476
        median_factor: 1.26509333461455
        worst_factor: 3.7277207533985885
        within_x1.25: 4
        within_x2: 6
    '15':
      holdout:
        n: 8
        n_missing: 0
        median_abs_log10: 0.26279414420383246
        worst_abs_log10: 1.1776994885112653
        median_factor: 1.8314461102480835
        worst_factor: 15.055649250923626
        within_x1.25: 3
        within_x2: 4
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 2830626.6020763544
  sensor.noise_std_m: 5.999307381854678e-10
  plant.friction.static_N: 0.047755985890951744
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 302.78813264304455
  controller_defaults.old_mrac_machine.feedforward_offset.1: 311.27615099367955
  reference.scaling.a_ref_m_s2@steps: 0.0016349999999999993
  reference.scaling.j_ref_m_s3@steps: 0.0024291510251014206
  reference.scaling.accel_exponent@t1819: 1.285
  reference.scaling.jerk_exponent@t1819: 1.0604265480150508
  metrics.window_s.0@t1819: 9.900000000000001e-11
only:
  reference.scaling.a_ref_m_s2@steps:
  - table18_19_velocity_sweep
  - table16_17_double_steps
  - table16_17_multi_step
  reference.scaling.j_ref_m_s3@steps:
  - table18_19_velocity_sweep
  - table16_17_double_steps
  - table16_17_multi_step
  reference.scaling.accel_exponent@t1819:
  - table18_19_velocity_sweep
  reference.scaling.jerk_exponent@t1819:
  - table18_19_velocity_sweep
  metrics.window_s.0@t1819:
  - table18_19_velocity_sweep
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
