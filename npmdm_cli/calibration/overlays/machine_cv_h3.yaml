# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:17:09.365869+00:00).
# Use: npmdm run CONFIG --model machine_cv_h3; --check compares `objective` (1 %).
# status: adopted by hand, on cross-validated scores only: the best adaptive median on the
# folds no structure looked at (t67, t1617: x1.19; docs/machine-model.md, "Cross-validation
# by experiment"). Its high-motion folds (t89, t1819) shaped H3 and cannot score it.
name: machine_cv_h3
status: adopted
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 
  with dp fitted)
fitted_on:
  calibration: configs/calibration/machine_cv_h3.yaml
  protocol: machine_all
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac,
    dfmrac_un)'
  - 'table14_15_sine_amplitudes: Tables 14, 15 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_double_steps: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table16_17_multi_step: Tables 16, 17 (old_mrac_machine, new_mrac, dfmrac)'
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.04881267987016129
scores:
  train:
    n: 246
    n_missing: 0
    median_abs_log10: 0.14104121452440432
    worst_abs_log10: 0.5156251436773468
    median_factor: 1.3836976855816834
    worst_factor: 3.2781222358922193
    within_x1.25: 95
    within_x2: 193
  holdout:
    n: 0
    n_missing: 0
  holdout_columns_of_training_tables:
    n: 0
    n_missing: 0
  holdout_tables:
    n: 0
    n_missing: 0
  per_table:
    '4':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.10835297750311504
        worst_abs_log10: 0.3712317591586008
        median_factor: 1.283373234260994
        worst_factor: 2.3508870257071823
        within_x1.25: 11
        within_x2: 21
    '5':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.06895404673284641
        worst_abs_log10: 0.3377435582649042
        median_factor: 1.1720713405850989
        worst_factor: 2.1764242602176878
        within_x1.25: 14
        within_x2: 21
    '6':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.09973813647686156
        worst_abs_log10: 0.3463164475756924
        median_factor: 1.258166555098987
        worst_factor: 2.21981329200397
        within_x1.25: 11
        within_x2: 22
    '7':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.11130162385565057
        worst_abs_log10: 0.449061765654934
        median_factor: 1.2921163557249915
        worst_factor: 2.812300769275871
        within_x1.25: 11
        within_x2: 20
    '8':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.06457186115148417
        worst_abs_log10: 0.24224887649764776
        median_factor: 1.1603041916411283
        worst_factor: 1.7468228992810395
        within_x1.25: 16
        within_x2: 24
    '9':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.1332808118862416
        worst_abs_log10: 0.3088125278993876
        median_factor: 1.3591920069160108
        worst_factor: 2.0361629365696774
        within_x1.25: 12
        within_x2: 22
    '14':
      train:
        n: 12
        n_missing: 0
        median_abs_log10: 0.1421379839644633
        worst_abs_log10: 0.5045139022243647
        median_factor: 1.3871964986847896
        worst_factor: 3.1953166486267497
        within_x1.25: 5
        within_x2: 9
    '15':
      train:
        n: 12
        n_missing: 0
        median_abs_log10: 0.0858830020268636
        worst_abs_log10: 0.3303291139853714
        median_factor: 1.2186612500524956
        worst_factor: 2.1395828789244487
        within_x1.25: 7
        within_x2: 11
    '16':
      train:
        n: 9
        n_missing: 0
        median_abs_log10: 0.14388472887881504
        worst_abs_log10: 0.21893318574756448
        median_factor: 1.3927870781546035
        worst_factor: 1.6555152503026085
        within_x1.25: 2
        within_x2: 9
    '17':
      train:
        n: 9
        n_missing: 0
        median_abs_log10: 0.13647385474316268
        worst_abs_log10: 0.41738488488994635
        median_factor: 1.3692219564497443
        worst_factor: 2.6144773568092226
        within_x1.25: 2
        within_x2: 7
    '18':
      train:
        n: 30
        n_missing: 0
        median_abs_log10: 0.39460673653042005
        worst_abs_log10: 0.5146572000267451
        median_factor: 2.480885589884854
        worst_factor: 3.270824182677085
        within_x1.25: 2
        within_x2: 5
    '19':
      train:
        n: 30
        n_missing: 0
        median_abs_log10: 0.21658802043161424
        worst_abs_log10: 0.5156251436773468
        median_factor: 1.6465996563294825
        worst_factor: 3.2781222358922193
        within_x1.25: 2
        within_x2: 22
  cross_validated:
    scored_folds:
    - t1617
    - t67
    looked_at:
    - t1415
    - t1819
    - t45
    - t89
    adaptive:
      n: 76
      n_missing: 0
      median_abs_log10: 0.07618724617728392
      median_factor: 1.1917557230609563
      within_x1_5: 0.8552631578947368
    high_motion_adaptive:
      n: 0
      n_missing: 0
    baseline:
      n: 38
      n_missing: 0
      median_abs_log10: 0.18915363213734002
      median_factor: 1.545801171646487
      within_x1_5: 0.4473684210526316
    all:
      n: 114
      n_missing: 0
      median_abs_log10: 0.09919788669719946
      median_factor: 1.2566024053593499
      within_x1_5: 0.7192982456140351
    per_fold:
      t45:
        adaptive:
          n: 88
          n_missing: 0
          median_abs_log10: 0.13504333504176957
          median_factor: 1.364719305064626
          within_x1_5: 0.6022727272727273
        baseline:
          n: 44
          n_missing: 0
          median_abs_log10: 0.05831392376366326
          median_factor: 1.1437047472422628
          within_x1_5: 0.8636363636363636
      t67:
        adaptive:
          n: 64
          n_missing: 0
          median_abs_log10: 0.07248087853600547
          median_factor: 1.1816282857264087
          within_x1_5: 0.9375
        baseline:
          n: 32
          n_missing: 0
          median_abs_log10: 0.22079651588560012
          median_factor: 1.6626334584131919
          within_x1_5: 0.375
      t89:
        adaptive:
          n: 64
          n_missing: 0
          median_abs_log10: 0.24023928391727878
          median_factor: 1.7387585714395881
          within_x1_5: 0.328125
        baseline:
          n: 32
          n_missing: 0
          median_abs_log10: 0.0687584702491877
          median_factor: 1.171543638774385
          within_x1_5: 1.0
      t1415:
        adaptive:
          n: 16
          n_missing: 0
          median_abs_log10: 0.08760989753923358
          median_factor: 1.2235166888642437
          within_x1_5: 0.6875
        baseline:
          n: 8
          n_missing: 0
          median_abs_log10: 0.14874687135971054
          median_factor: 1.4084676334476522
          within_x1_5: 0.75
      t1617:
        adaptive:
          n: 12
          n_missing: 0
          median_abs_log10: 0.18975398743407712
          median_factor: 1.5479395171595853
          within_x1_5: 0.4166666666666667
        baseline:
          n: 6
          n_missing: 0
          median_abs_log10: 0.10786321013394772
          median_factor: 1.2819267502003937
          within_x1_5: 0.8333333333333334
      t1819:
        adaptive:
          n: 72
          n_missing: 0
          median_abs_log10: 0.3060010436764667
          median_factor: 2.02302404031049
          within_x1_5: 0.4861111111111111
        baseline:
          n: 36
          n_missing: 0
          median_abs_log10: 0.3245636764505736
          median_factor: 2.1113667426482343
          within_x1_5: 0.2777777777777778
    band:
      kind: conformal
      level: 0.8
      halfwidth_log10:
        adaptive: 0.13999607762885838
        baseline: 0.38413608282188166
      out_of_fold_coverage:
        overall:
          n: 114
          inside: 86
          coverage: 0.7543859649122807
          no_band: 0
          median_width: 5.215267297187135
        adaptive:
          n: 76
          inside: 67
          coverage: 0.881578947368421
          no_band: 0
          median_width: 5.215267297187135
        high-motion adaptive:
          n: 0
          inside: 0
          coverage:
          no_band: 0
          median_width:
        baseline:
          n: 38
          inside: 19
          coverage: 0.5
          no_band: 0
          median_width: 2.373316535801041
      per_fold:
        t1617:
          adaptive:
            halfwidth_log10: 0.12823639327274164
            n: 12
            inside: 3
          baseline:
            halfwidth_log10: 0.3983430111986806
            n: 6
            inside: 6
        t67:
          adaptive:
            halfwidth_log10: 0.3586382860762404
            n: 64
            inside: 64
          baseline:
            halfwidth_log10: 0.18767783256925705
            n: 32
            inside: 13
      scored_folds:
      - t1617
      - t67
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 310354.47512658976
  sensor.noise_std_m: 6.989700569897355e-10
  plant.friction.static_N: 0.5229354246112391
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 272.56837652352414
  controller_defaults.old_mrac_machine.feedforward_offset.1: 295.124440472536
  controller_defaults.new_mrac.feedforward_offset.0: -71.90086732598652
  controller_defaults.mrac_un.feedforward_offset.0: -71.90086732598652
  controller_defaults.dfmrac.feedforward_offset.0: -71.90086732598652
  controller_defaults.dfmrac_un.feedforward_offset.0: -71.90086732598652
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -71.90086732598652
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -71.90086732598652
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
