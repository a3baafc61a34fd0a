# Fitted by `npmdm calibrate /tmp/fit4/npmdm_fit4_tol3.yaml` (2026-12-18T15:46:23.993325+00:00).
# Use: npmdm reproduce --model npmdm_fit4_tol3; --check compares `objective` (1 %).
name: npmdm_fit4_tol3
calibration: /tmp/fit4/npmdm_fit4_tol3.yaml
protocol: machine
objective: 0.005592580429121612
summary:
  train:
    n: 108
    n_missing: 0
    median_abs_log10: 0.038689013519558196
    worst_abs_log10: 0.19027337287486903
    median_factor: 1.093173294238404
    worst_factor: 1.5497918505959711
    within_x1.25: 83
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
        median_abs_log10: 0.08073629770552815
        worst_abs_log10: 0.1661577887133313
        median_factor: 1.2043044682936537
        worst_factor: 1.4660804033793664
        within_x1.25: 13
        within_x2: 22
    '5':
      train:
        n: 22
        n_missing: 0
        median_abs_log10: 0.038689013519558196
        worst_abs_log10: 0.14964813849704564
        median_factor: 1.093173294238404
        worst_factor: 1.4113935828205748
        within_x1.25: 20
        within_x2: 22
    '6':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.06050738461341377
        worst_abs_log10: 0.15968364757316894
        median_factor: 1.1494957889360857
        worst_factor: 1.444387254780013
        within_x1.25: 13
        within_x2: 16
    '7':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.12299594685867112
        worst_abs_log10: 0.19027337287486903
        median_factor: 1.3273820696095697
        worst_factor: 1.5497918505959711
        within_x1.25: 5
        within_x2: 16
    '8':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.00680277973893653
        worst_abs_log10: 0.0605028849380342
        median_factor: 1.0157873024095088
        worst_factor: 1.1494838792035866
        within_x1.25: 16
        within_x2: 16
    '9':
      train:
        n: 16
        n_missing: 0
        median_abs_log10: 0.011067927480518831
        worst_abs_log10: 0.03480810957931912
        median_factor: 1.025812359788843
        worst_factor: 1.08344809318365
        within_x1.25: 16
        within_x2: 16
set:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  controller_defaults.pi_sfc.feedforward_offset.1: 312.6992219069999
  controller_defaults.old_mrac_machine.feedforward_offset.1: 321.28888326727963
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 268.41265452179243
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 268.00516434930546
  plant.lugre.sigma0_N_per_m: 2805617.563691544
  sensor.noise_std_m: 6.125922893806432e-10
  plant.friction.static_N: 0.03927480889750672
only:
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
