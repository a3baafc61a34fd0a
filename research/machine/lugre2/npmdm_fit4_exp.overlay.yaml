# configs/machine/npmdm_fit4.yaml (objective: RK4's) with plant.lugre.integrator: exponential added (lugre2).
# Fitted by `npmdm calibrate configs/calibration/npmdm_fit4.yaml` (2026-12-18T15:15:01.791057+00:00).
# Use: npmdm reproduce --model npmdm_fit4; --check compares `objective` (1 %).
name: npmdm_fit4_exp
calibration: research/machine/lugre2/npmdm_fit4_exp.yaml
protocol: machine
objective: 0.006201779642136409
summary:
  train:
    n: 108
    n_missing: 0
    median_abs_log10: 0.03241442677737538
    worst_abs_log10: 0.22408397232282684
    median_factor: 1.0774929239727322
    worst_factor: 1.6752667632690972
    within_x1.25: 84
    within_x2: 108
  holdout:
    n: 366
    n_missing: 0
    median_abs_log10: 0.3826376346070869
    worst_abs_log10: 1.4777581876108945
    median_factor: 2.413446269683557
    worst_factor: 30.044030044585217
    within_x1.25: 46
    within_x2: 160
  holdout_columns_of_training_tables:
    n: 216
    n_missing: 0
    median_abs_log10: 0.2774136327340805
    worst_abs_log10: 1.2878266028261827
    median_factor: 1.894146791754342
    worst_factor: 19.401111107830673
    within_x1.25: 30
    within_x2: 116
  holdout_tables:
    n: 150
    n_missing: 0
    median_abs_log10: 0.7916200183452105
    worst_abs_log10: 1.4777581876108945
    median_factor: 6.188993382725543
    worst_factor: 30.044030044585217
    within_x1.25: 16
    within_x2: 44
  per_table:
    '4':
      holdout:
        n: 44
        n_missing: 0
        median_abs_log10: 0.2611765855625712
        worst_abs_log10: 0.6958864835510432
        median_factor: 1.8246374550912379
        worst_factor: 4.964625384742986
        within_x1.25: 11
        within_x2: 26
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.07944461429818253
        worst_abs_log10: 0.22408397232282684
        median_factor: 1.2007279340666641
        worst_factor: 1.6752667632690972
        within_x1.25: 13
        within_x2: 22
    '5':
      holdout:
        n: 44
        n_missing: 0
        median_abs_log10: 0.18459140779083727
        worst_abs_log10: 1.2878266028261827
        median_factor: 1.5296476639336096
        worst_factor: 19.401111107830673
        within_x1.25: 7
        within_x2: 36
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.02243353543403659
        worst_abs_log10: 0.15468762747752007
        median_factor: 1.0530125214256263
        worst_factor: 1.4278665756028746
        within_x1.25: 20
        within_x2: 22
    '6':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.2059304946111754
        worst_abs_log10: 0.45038696344317264
        median_factor: 1.606684095383426
        worst_factor: 2.8208952753747383
        within_x1.25: 3
        within_x2: 23
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.06176867699337543
        worst_abs_log10: 0.14314102544709933
        median_factor: 1.152839045023939
        worst_factor: 1.390404054219576
        within_x1.25: 11
        within_x2: 16
    '7':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.22878574644222333
        worst_abs_log10: 0.47273461282076257
        median_factor: 1.6935021269893922
        worst_factor: 2.9698506709923027
        within_x1.25: 5
        within_x2: 22
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.09438454043816355
        worst_abs_log10: 0.1937526006418169
        median_factor: 1.2427521994573887
        worst_factor: 1.5622574365458242
        within_x1.25: 8
        within_x2: 16
    '8':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.5717683231691022
        worst_abs_log10: 0.7713763531825966
        median_factor: 3.7305109850178706
        worst_factor: 5.90712761385109
        within_x1.25: 4
        within_x2: 9
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.005219670175758992
        worst_abs_log10: 0.03875970038291607
        median_factor: 1.0120912499518984
        worst_factor: 1.0933512363569686
        within_x1.25: 16
        within_x2: 16
    '9':
      holdout:
        n: 32
        n_missing: 0
        median_abs_log10: 0.8050676357674375
        worst_abs_log10: 0.8314234556863835
        median_factor: 6.38362895241852
        worst_factor: 6.783025592748989
        within_x1.25: 0
        within_x2: 0
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.00883934192983171
        worst_abs_log10: 0.03686873121133143
        median_factor: 1.0205618785583699
        worst_factor: 1.0886010057219213
        within_x1.25: 16
        within_x2: 16
    '14':
      holdout:
        n: 12
        n_missing: 0
        median_abs_log10: 0.14490415118616293
        worst_abs_log10: 0.494410230790436
        median_factor: 1.3960602164939533
        worst_factor: 3.121837051926377
        within_x1.25: 3
        within_x2: 9
    '15':
      holdout:
        n: 12
        n_missing: 0
        median_abs_log10: 0.12516091667011742
        worst_abs_log10: 1.090465532770794
        median_factor: 1.3340156258426876
        worst_factor: 12.315882384234433
        within_x1.25: 4
        within_x2: 8
    '16':
      holdout:
        n: 9
        n_missing: 0
        median_abs_log10: 0.3573556662418813
        worst_abs_log10: 0.6850181627950525
        median_factor: 2.2769613890195664
        worst_factor: 4.841926167646404
        within_x1.25: 1
        within_x2: 4
    '17':
      holdout:
        n: 9
        n_missing: 0
        median_abs_log10: 0.14881090468894795
        worst_abs_log10: 0.9295152415432683
        median_factor: 1.4086753163093977
        worst_factor: 8.501885299880989
        within_x1.25: 2
        within_x2: 5
    '18':
      holdout:
        n: 54
        n_missing: 0
        median_abs_log10: 0.9383752519926533
        worst_abs_log10: 1.0775686265907274
        median_factor: 8.677112975808779
        worst_factor: 11.955524302272702
        within_x1.25: 4
        within_x2: 10
    '19':
      holdout:
        n: 54
        n_missing: 0
        median_abs_log10: 1.2144872270113805
        worst_abs_log10: 1.4777581876108945
        median_factor: 16.38653866302074
        worst_factor: 30.044030044585217
        within_x1.25: 2
        within_x2: 8
set:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  controller_defaults.pi_sfc.feedforward_offset.1: 287.8165620338575
  controller_defaults.old_mrac_machine.feedforward_offset.1: 299.79803116045014
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 267.0386076488442
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 266.6598297593271
  plant.lugre.sigma0_N_per_m: 2941307.328413924
  sensor.noise_std_m: 6.055469513257622e-10
  plant.friction.static_N: 0.062116235578938014
only:
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
