# HYPOTHESIS, not a calibration: machine's fitted values plus hypothesis H3 (README "Which
# candidate produces the machine's signatures"): the new controllers and their reduced forms
# run without the spring feed-forward term of Eq. 26, dp = -c/g = -42.714 u/m on K~_f[0].
# dp is NOT fitted. H3 was formed AFTER looking at the DFMRAC columns of Table 9, so the
# adaptive cells of Tables 8/9 are not a clean test of it; Tables 4-7 and 14-19 are. dp
# touches only the new controllers, so the training cells (and scores) are machine's.
# Use: npmdm reproduce --model machine_h3 (no --check: there is no committed objective).
name: machine_h3
status: hypothesis
description: 'machine plus hypothesis H3: the new controllers without the spring feed-forward term of
  Eq. 26 (dp = -c/g, not fitted)'
fitted_on:
  calibration: configs/calibration/machine.yaml (values of machine; dp NOT fitted)
  protocol: machine
  training:
  - 'sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine)'
  - 'table06_07_sine_frequency_100nm: Tables 6, 7 (pi_sfc, old_mrac_machine)'
  - 'table08_09_sine_frequency_1mm: Tables 8, 9 (pi_sfc, old_mrac_machine)'
  looked_at_tables:
  - '9'
objective: null
scores: {}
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
  controller_defaults.new_mrac.feedforward_offset.0: -42.714
  controller_defaults.mrac_un.feedforward_offset.0: -42.714
  controller_defaults.dfmrac.feedforward_offset.0: -42.714
  controller_defaults.dfmrac_un.feedforward_offset.0: -42.714
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -42.714
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -42.714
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
