# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3_law.yaml` (2026-12-24T05:18:10.011192+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3_law/machine_cv_h3_law.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3_law
status: hypothesis
description: machine_cv_h3 with one position feed-forward offset dp per adaptive law (new MRAC family,
  DFMRAC family)
fitted_on:
  calibration: configs/calibration/machine_cv_h3_law.yaml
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
objective: 0.047723719417049996
scores:
  train:
    n: 246
    n_missing: 0
    median_abs_log10: 0.13575159395201702
    worst_abs_log10: 0.5155848641484229
    median_factor: 1.3669467411349205
    worst_factor: 3.27781821384752
    within_x1.25: 96
    within_x2: 199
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
        median_abs_log10: 0.10826482305452648
        worst_abs_log10: 0.37236602303960553
        median_factor: 1.2831127575958818
        worst_factor: 2.3570349541790487
        within_x1.25: 11
        within_x2: 21
    '5':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.05932882269286675
        worst_abs_log10: 0.37902304864924985
        median_factor: 1.1463805860932228
        worst_factor: 2.39344277657608
        within_x1.25: 16
        within_x2: 23
    '6':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.09967704250780572
        worst_abs_log10: 0.3464388160185554
        median_factor: 1.2579895761469464
        worst_factor: 2.2204388430513955
        within_x1.25: 11
        within_x2: 22
    '7':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.1112102547721543
        worst_abs_log10: 0.44934353341152344
        median_factor: 1.2918445423034421
        worst_factor: 2.8141259658293793
        within_x1.25: 11
        within_x2: 20
    '8':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.06674185501099636
        worst_abs_log10: 0.23887583574486324
        median_factor: 1.1661162705703068
        worst_factor: 1.733308376188136
        within_x1.25: 16
        within_x2: 24
    '9':
      train:
        n: 24
        n_missing: 0
        median_abs_log10: 0.1350377582628985
        worst_abs_log10: 0.2621179568035861
        median_factor: 1.3647017808057695
        worst_factor: 1.8285968057929824
        within_x1.25: 10
        within_x2: 24
    '14':
      train:
        n: 12
        n_missing: 0
        median_abs_log10: 0.14219553266683183
        worst_abs_log10: 0.4510926141859942
        median_factor: 1.3873803293601672
        worst_factor: 2.825482450581911
        within_x1.25: 5
        within_x2: 9
    '15':
      train:
        n: 12
        n_missing: 0
        median_abs_log10: 0.08589427608416705
        worst_abs_log10: 0.3222356740095663
        median_factor: 1.2186928862709432
        worst_factor: 2.1000792023130073
        within_x1.25: 7
        within_x2: 11
    '16':
      train:
        n: 9
        n_missing: 0
        median_abs_log10: 0.16893031995469196
        worst_abs_log10: 0.2485268970854674
        median_factor: 1.4754697836651993
        worst_factor: 1.7722578026740243
        within_x1.25: 3
        within_x2: 9
    '17':
      train:
        n: 9
        n_missing: 0
        median_abs_log10: 0.13675221163098442
        worst_abs_log10: 0.40272324089524036
        median_factor: 1.3700998274476244
        worst_factor: 2.5276866859593197
        within_x1.25: 2
        within_x2: 7
    '18':
      train:
        n: 30
        n_missing: 0
        median_abs_log10: 0.4030046168430639
        worst_abs_log10: 0.5064041461879019
        median_factor: 2.5293248847315533
        worst_factor: 3.2092544064950004
        within_x1.25: 2
        within_x2: 5
    '19':
      train:
        n: 30
        n_missing: 0
        median_abs_log10: 0.21750385618574886
        worst_abs_log10: 0.5155848641484229
        median_factor: 1.6500756526000209
        worst_factor: 3.27781821384752
        within_x1.25: 2
        within_x2: 24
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
      median_abs_log10: 0.076068810808821
      median_factor: 1.191430766631581
      within_x1_5: 0.8421052631578947
    high_motion_adaptive:
      n: 0
      n_missing: 0
    baseline:
      n: 38
      n_missing: 0
      median_abs_log10: 0.18611481867566873
      median_factor: 1.5350227581227975
      within_x1_5: 0.47368421052631576
    all:
      n: 114
      n_missing: 0
      median_abs_log10: 0.09780246809495062
      median_factor: 1.2525713333047481
      within_x1_5: 0.7192982456140351
    per_fold:
      t45:
        adaptive:
          n: 88
          n_missing: 0
          median_abs_log10: 0.14263372591735232
          median_factor: 1.3887808709832306
          within_x1_5: 0.6022727272727273
        baseline:
          n: 44
          n_missing: 0
          median_abs_log10: 0.03728733999883767
          median_factor: 1.089650794877127
          within_x1_5: 0.9090909090909091
      t67:
        adaptive:
          n: 64
          n_missing: 0
          median_abs_log10: 0.07248123649132263
          median_factor: 1.181629259651521
          within_x1_5: 0.9375
        baseline:
          n: 32
          n_missing: 0
          median_abs_log10: 0.22087465060705902
          median_factor: 1.662932612775948
          within_x1_5: 0.375
      t89:
        adaptive:
          n: 64
          n_missing: 0
          median_abs_log10: 0.19718596414078549
          median_factor: 1.574656985505969
          within_x1_5: 0.4375
        baseline:
          n: 32
          n_missing: 0
          median_abs_log10: 0.08491806894931372
          median_factor: 1.215956584886827
          within_x1_5: 1.0
      t1415:
        adaptive:
          n: 16
          n_missing: 0
          median_abs_log10: 0.0868314980751696
          median_factor: 1.2213257060406573
          within_x1_5: 0.6875
        baseline:
          n: 8
          n_missing: 0
          median_abs_log10: 0.17153973629027708
          median_factor: 1.4843616872899954
          within_x1_5: 0.5
      t1617:
        adaptive:
          n: 12
          n_missing: 0
          median_abs_log10: 0.193752870025405
          median_factor: 1.5622584055810338
          within_x1_5: 0.3333333333333333
        baseline:
          n: 6
          n_missing: 0
          median_abs_log10: 0.11286121206642413
          median_factor: 1.2967647963027804
          within_x1_5: 1.0
      t1819:
        adaptive:
          n: 72
          n_missing: 0
          median_abs_log10: 0.2934363342860649
          median_factor: 1.9653338499232036
          within_x1_5: 0.4444444444444444
        baseline:
          n: 36
          n_missing: 0
          median_abs_log10: 0.3414223162839809
          median_factor: 2.1949382980209133
          within_x1_5: 0.2777777777777778
    band:
      kind: conformal
      level: 0.8
      halfwidth_log10:
        adaptive: 0.1429974602133112
        baseline: 0.3842919479522612
      out_of_fold_coverage:
        overall:
          n: 114
          inside: 84
          coverage: 0.7368421052631579
          no_band: 0
          median_width: 5.54395496344684
        adaptive:
          n: 76
          inside: 67
          coverage: 0.881578947368421
          no_band: 0
          median_width: 5.54395496344684
        high-motion adaptive:
          n: 0
          inside: 0
          coverage: null
          no_band: 0
          median_width: null
        baseline:
          n: 38
          inside: 17
          coverage: 0.4473684210526316
          no_band: 0
          median_width: 2.1674599275432804
      scored_folds:
      - t1617
      - t67
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 311160.5699528533
  sensor.noise_std_m: 6.989992556620602e-10
  plant.friction.static_N: 0.5158236640903043
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 272.59656020273917
  controller_defaults.old_mrac_machine.feedforward_offset.1: 295.0983489126223
  controller_defaults.new_mrac.feedforward_offset.0: -81.67014592351762
  controller_defaults.dfmrac.feedforward_offset.0: -62.80511330159502
  controller_defaults.mrac_un.feedforward_offset.0: -81.67014592351762
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -81.67014592351762
  controller_defaults.dfmrac_un.feedforward_offset.0: -62.80511330159502
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -62.80511330159502
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
