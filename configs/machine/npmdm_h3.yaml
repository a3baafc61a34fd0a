# HYPOTHESIS overlay, not a calibration: npmdm_fit_v1's fitted values (the first fit) plus the research notes'
# hypothesis H3 (research/machine/FINDINGS.md section 5b): the new controllers (new_mrac,
# mrac_un, dfmrac, dfmrac_un) run without the spring feed-forward term of Eq. 26, i.e.
# dp = -c/g = -42.714 u/m on K~_f[0] (controller_defaults.<preset>.feedforward_offset.0).
# dp is NOT fitted; it is fixed by that structural argument. But H3 was formed AFTER looking at
# the DFMRAC columns of Table 9, so those hold-out cells (and the other adaptive columns of
# Tables 8/9) are not a clean test of it. Not physics: an implementation-mismatch hypothesis.
# Use: npmdm reproduce --model npmdm_h3 (no --check: there is no committed objective).
name: npmdm_h3
calibration: configs/calibration/npmdm_fit_v1.yaml (values of npmdm_fit_v1; dp NOT fitted)
protocol: machine
objective: null
summary: {}
set:
  plant.friction_model: lugre
  plant.lugre.sigma1_N_s_per_m: 1000.0
  plant.friction.static_N: 3.0
  controller_defaults.pi_sfc.feedforward_offset.1: 197.68884754126535
  controller_defaults.old_mrac_machine.feedforward_offset.1: 197.31995625322844
  plant.lugre.sigma0_N_per_m: 2295553.784126871
  sensor.noise_std_m: 5.566364588330102e-10
  controller_defaults.new_mrac.feedforward_offset.0: -42.714
  controller_defaults.mrac_un.feedforward_offset.0: -42.714
  controller_defaults.dfmrac.feedforward_offset.0: -42.714
  controller_defaults.dfmrac_un.feedforward_offset.0: -42.714
