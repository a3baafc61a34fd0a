# Fitted by `npmdm calibrate configs/calibration/machine_cv_h3.yaml` (2026-12-24T02:11:19.845631+00:00).
# Use: npmdm run CONFIG --model research/calibrations/cv/machine_cv_h3/t1617.yaml; --check compares `objective` (1 %).
# status: a new model is a hypothesis until it is reviewed and set `adopted` by hand.
name: machine_cv_h3.t1617
status: hypothesis
description: machine_cv plus a position feed-forward offset dp shared by the new controllers (H3 with
  dp fitted)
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
  - 'table18_19_velocity_sweep: Tables 18, 19 (pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un)'
objective: 0.04959287694370229
scores:
  fold: t1617
  adaptive:
    n: 12
    n_missing: 0
    median_abs_log10: 0.18975398743407712
    median_factor: 1.5479395171595853
    within_x1_5: 0.4166666666666667
  high_motion_adaptive:
    n: 0
    n_missing: 0
  baseline:
    n: 6
    n_missing: 0
    median_abs_log10: 0.10786321013394772
    median_factor: 1.2819267502003937
    within_x1_5: 0.8333333333333334
plant:
  plant.friction_model: lugre
  plant.lugre.integrator: exponential
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  plant.lugre.sigma0_N_per_m: 318994.0809841979
  sensor.noise_std_m: 6.986274773144819e-10
  plant.friction.static_N: 0.5328264380559565
implementation:
  controller_defaults.pi_sfc.feedforward_offset.1: 272.6512681732322
  controller_defaults.old_mrac_machine.feedforward_offset.1: 294.77167398546226
  controller_defaults.new_mrac.feedforward_offset.0: -73.69353724198736
  controller_defaults.mrac_un.feedforward_offset.0: -73.69353724198736
  controller_defaults.dfmrac.feedforward_offset.0: -73.69353724198736
  controller_defaults.dfmrac_un.feedforward_offset.0: -73.69353724198736
only: {}
fitted_under:
  dob.kind:
  - classical
  sample_time_s:
  - 0.0001
  plant.parameters:
  - table10
