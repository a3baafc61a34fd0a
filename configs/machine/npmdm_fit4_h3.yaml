# HYPOTHESIS overlay, not a calibration: npmdm_fit4's fitted values plus hypothesis H3 exactly as
# in npmdm_fit3_h3.yaml (README "Which candidate produces the machine's signatures"; research
# notes research/machine/FINDINGS.md section 5b): the new controllers and their reduced
# forms run without the spring feed-forward term of Eq. 26, dp = -c/g = -42.714 u/m on
# K~_f[0]. dp is NOT fitted. H3 was formed AFTER looking at the DFMRAC columns of Table 9, so the
# adaptive cells of Tables 8/9 are not a clean test of it; Tables 4-7 and 14-19 are. dp touches
# only the new controllers, so the training cells are npmdm_fit4's.
# Use: npmdm reproduce --model npmdm_fit4_h3 (no --check: there is no committed objective).
name: npmdm_fit4_h3
calibration: configs/calibration/npmdm_fit4.yaml (values of npmdm_fit4; dp NOT fitted)
protocol: machine
objective: null
summary: {}
set:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  plant.friction.coulomb_N: 0.0462227339632268
  controller_defaults.pi_sfc.feedforward_offset.1: 287.8165620338575
  controller_defaults.old_mrac_machine.feedforward_offset.1: 299.79803116045014
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 267.0386076488442
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 266.6598297593271
  plant.lugre.sigma0_N_per_m: 2941307.328413924
  sensor.noise_std_m: 6.055469513257622e-10
  plant.friction.static_N: 0.062116235578938014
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
