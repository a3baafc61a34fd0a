# HYPOTHESIS overlay, not a calibration: npmdm_fit3's fitted values (the third fit) plus the
# research notes' hypothesis H3 (research/machine/FINDINGS.md section 5b): the new
# controllers (new_mrac, mrac_un, dfmrac, dfmrac_un, and their reduced forms new_mrac_reduced,
# dfmrac_reduced of Figures 42/57: the same implementation without u_ad,1, u_ad,2) run without
# the spring feed-forward term of Eq. 26, i.e. dp = -c/g = -42.714 u/m on K~_f[0]
# (controller_defaults.<preset>.feedforward_offset.0).
# dp is NOT fitted; it is fixed by that structural argument (an input error prop. to r gives a
# tracking error prop. to r', tau = 42.714 / k_I = 2.1e-5 s). H3 was formed AFTER looking at the
# DFMRAC columns of Table 9, so the adaptive cells of Tables 8/9 are not a clean test of it;
# Tables 4-7 and 14-19 are. Not physics: an implementation-mismatch hypothesis. dp touches only
# the new controllers, so the training cells (PI-SFC, old MRAC) are npmdm_fit3's.
# Use: npmdm reproduce --model npmdm_fit3_h3 (no --check: there is no committed objective).
name: npmdm_fit3_h3
calibration: configs/calibration/npmdm_fit3.yaml (values of npmdm_fit3; dp NOT fitted)
protocol: machine
objective: null
summary: {}
set:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 393.0923651751264
  controller_defaults.pi_sfc.feedforward_offset.1: 287.8165620338575
  controller_defaults.old_mrac_machine.feedforward_offset.1: 291.06604967033996
  controller_defaults.pi_sfc.feedforward_offset.1@t67: 5.576184589485382e-06
  controller_defaults.old_mrac_machine.feedforward_offset.1@t67: 0.0025646715852547857
  controller_defaults.pi_sfc.feedforward_offset.1@t89: 267.0386076488442
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89: 266.6598297593271
  plant.lugre.sigma0_N_per_m: 2941307.328413924
  sensor.noise_std_m: 6.055469513257622e-10
  plant.friction.coulomb_N: 0.0462227339632268
  plant.friction.static_N: 0.062116235578938014
  controller_defaults.new_mrac.feedforward_offset.0: -42.714
  controller_defaults.mrac_un.feedforward_offset.0: -42.714
  controller_defaults.dfmrac.feedforward_offset.0: -42.714
  controller_defaults.dfmrac_un.feedforward_offset.0: -42.714
  controller_defaults.new_mrac_reduced.feedforward_offset.0: -42.714
  controller_defaults.dfmrac_reduced.feedforward_offset.0: -42.714
only:
  controller_defaults.pi_sfc.feedforward_offset.1@t67:
  - table06_07_sine_frequency_100nm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t67:
  - table06_07_sine_frequency_100nm
  controller_defaults.pi_sfc.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
  controller_defaults.old_mrac_machine.feedforward_offset.1@t89:
  - table08_09_sine_frequency_1mm
