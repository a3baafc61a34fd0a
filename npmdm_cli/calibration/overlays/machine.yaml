# The machine model adopted until cross-validation by experiment chose machine_cv_h3
# (docs/machine-model.md, "Cross-validation by experiment"); fitted by `npmdm calibrate configs/calibration/machine.yaml`
# (2026-12-18T18:29:54+00:00). plant: physics; implementation: how the
# machine's controllers were built (feed-forward offset dv, not physics).
# Use: npmdm run CONFIG --model machine; npmdm reproduce --model machine.
# --check compares `objective` (1 %).
name: machine
status: hypothesis
description: LuGre friction (exponential bristle update), sensor noise and a feed-forward offset of the
  baseline controllers, fitted to Tables 4-9's baseline columns
fitted_on:
  calibration: configs/calibration/machine.yaml
  protocol: machine
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine)'
  # the dv placement (the baselines only) was chosen after reading the adaptive columns
  looked_at_tables: ['4', '5', '8', '9']
objective: 0.005778102105454764
scores:
  train:
    n: 108
    n_missing: 0
    median_abs_log10: 0.03291723937085922
    worst_abs_log10: 0.20001615033644723
    median_factor: 1.0787411340732005
    worst_factor: 1.5849521318105642
    within_x1.25: 84
    within_x2: 108
  holdout:
    n: 366
    n_missing: 0
    median_abs_log10: 0.3687697904387566
    worst_abs_log10: 1.5341328737536348
    median_factor: 2.3375978031164197
    worst_factor: 34.208408820013716
    within_x1.25: 49
    within_x2: 164
  holdout_columns_of_training_tables:
    n: 216
    n_missing: 0
    median_abs_log10: 0.26517108890959545
    worst_abs_log10: 1.379726688558352
    median_factor: 1.8414973105156143
    worst_factor: 23.973237535730995
    within_x1.25: 28
    within_x2: 119
  holdout_tables:
    n: 150
    n_missing: 0
    median_abs_log10: 0.857200974337982
    worst_abs_log10: 1.5341328737536348
    median_factor: 7.197819876289794
    worst_factor: 34.208408820013716
    within_x1.25: 21
    within_x2: 45
  per_table:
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
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.0791676896658541
        worst_abs_log10: 0.17896763100262408
        median_factor: 1.199962542917513
        worst_factor: 1.5099676085043103
        within_x1.25: 13
        within_x2: 22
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
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.028514963550881553
        worst_abs_log10: 0.15993371194848707
        median_factor: 1.0678615849151296
        worst_factor: 1.4452191645029073
        within_x1.25: 20
        within_x2: 22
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
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.06096468041904992
        worst_abs_log10: 0.16409293308057835
        median_factor: 1.150706802365636
        worst_factor: 1.459126459981243
        within_x1.25: 13
        within_x2: 16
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
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.12035142668775975
        worst_abs_log10: 0.20001615033644723
        median_factor: 1.3193238902381836
        worst_factor: 1.5849521318105642
        within_x1.25: 6
        within_x2: 16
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
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.005921592392181457
        worst_abs_log10: 0.053879424952305674
        median_factor: 1.0137283505066346
        worst_factor: 1.1320860136841309
        within_x1.25: 16
        within_x2: 16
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
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.008814253773964746
        worst_abs_log10: 0.03526140700820236
        median_factor: 1.0205029248368265
        worst_factor: 1.0845795388997501
        within_x1.25: 16
        within_x2: 16
    '14':
      holdout:
        n: 12
        n_missing: 0
        median_abs_log10: 0.12997270223727075
        worst_abs_log10: 0.5714433715466476
        median_factor: 1.348878095625725
        worst_factor: 3.7277207533985885
        within_x1.25: 5
        within_x2: 9
    '15':
      holdout:
        n: 12
        n_missing: 0
        median_abs_log10: 0.12939204946950206
        worst_abs_log10: 1.1776994885112653
        median_factor: 1.3470758474383133
        worst_factor: 15.055649250923626
        within_x1.25: 5
        within_x2: 8
    '16':
      holdout:
        n: 9
        n_missing: 0
        median_abs_log10: 0.3053759334222312
        worst_abs_log10: 0.7593713619382624
        median_factor: 2.0201142557321563
        worst_factor: 5.746075948191021
        within_x1.25: 2
        within_x2: 4
    '17':
      holdout:
        n: 9
        n_missing: 0
        median_abs_log10: 0.16318039140463758
        worst_abs_log10: 0.9671684541719509
        median_factor: 1.4560637551844677
        worst_factor: 9.271893919218853
        within_x1.25: 3
        within_x2: 5
    '18':
      holdout:
        n: 54
        n_missing: 0
        median_abs_log10: 1.00359686738988
        worst_abs_log10: 1.1684681014556233
        median_factor: 10.083164846463095
        worst_factor: 14.739002803301343
        within_x1.25: 3
        within_x2: 10
    '19':
      holdout:
        n: 54
        n_missing: 0
        median_abs_log10: 1.237398683184605
        worst_abs_log10: 1.5341328737536348
        median_factor: 17.274229419819058
        worst_factor: 34.208408820013716
        within_x1.25: 3
        within_x2: 9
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
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 266.42721694406066
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 267.70003427793864
only:
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
