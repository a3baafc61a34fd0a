# Fitted by `npmdm calibrate research/machine/fit4_cold/npmdm_fit4_cold.yaml` (2026-12-18T17:55:02.472169+00:00).
# Use: npmdm reproduce --model npmdm_fit4_cold; --check compares `objective` (1 %).
name: npmdm_fit4_cold
calibration: research/machine/fit4_cold/npmdm_fit4_cold.yaml
protocol: machine
objective: 0.005512044709201301
summary:
  train:
    n: 108
    n_missing: 0
    median_abs_log10: 0.046063234456448734
    worst_abs_log10: 0.19801391729829673
    median_factor: 1.111893610226429
    worst_factor: 1.5776618262671964
    within_x1.25: 89
    within_x2: 108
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
        n: 22
        n_missing: 0
        median_abs_log10: 0.06212440993788594
        worst_abs_log10: 0.15839318358933743
        median_factor: 1.153783728527212
        worst_factor: 1.4401017680744674
        within_x1.25: 18
        within_x2: 22
    '5':
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.06408595552735014
        worst_abs_log10: 0.1416723657130495
        median_factor: 1.1590067239695263
        worst_factor: 1.3857100467182886
        within_x1.25: 20
        within_x2: 22
    '6':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.060821293721346106
        worst_abs_log10: 0.15115488697957483
        median_factor: 1.1503269476340325
        worst_factor: 1.4162987993380687
        within_x1.25: 14
        within_x2: 16
    '7':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.13671100374978284
        worst_abs_log10: 0.19801391729829673
        median_factor: 1.3699698321683407
        worst_factor: 1.5776618262671964
        within_x1.25: 5
        within_x2: 16
    '8':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.007840512689724225
        worst_abs_log10: 0.07599953591842934
        median_factor: 1.018217396253115
        worst_factor: 1.1912407350819663
        within_x1.25: 16
        within_x2: 16
    '9':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.012815014017280541
        worst_abs_log10: 0.03316677813554581
        median_factor: 1.029947325088152
        worst_factor: 1.0793611398332572
        within_x1.25: 16
        within_x2: 16
set:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  controller_defaults.pi_sfc.feedforward_offset.1: 338.0540767963551
  controller_defaults.old_mrac_machine.feedforward_offset.1: 348.24759537875116
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 269.49467006948277
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 269.05681856607936
  plant.lugre.sigma0_N_per_m: 2883152.099345258
  sensor.noise_std_m: 6.111729969554272e-10
  plant.friction.static_N: 0.024380371635770948
only:
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
