# Sensitivity of the Chapter-5 step test (10 mm at 5 mm/s, Table 18/19's last row) to k_atg.
# At the Table-2-calibrated k_atg = 110 the Table-10 friction is soft (atan(110 v) reaches
# 0.5 only at 5 mm/s); with a sharper sign (k_atg >= 1e3) the Table-10 friction (F_s = 5 N)
# with the spring at 10 mm needs more than the saturation allows, and the integrator winds
# up: errors of 0.25-2 mm for every controller. See README "Reproducing the thesis".
name: sensitivity_katg_velocity
description: 10 mm step at 5 mm/s against k_atg
duration_s: 5.333
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical}
controllers: [pi_sfc, old_mrac_machine, new_mrac, dfmrac]
reference: {kind: multi_step, waypoints_m: [1.0e-2], dwell_s: 2.0, start_s: 1.0, v_max_m_s: 5.0e-3, limits: scaled}
sweep:
  product:
    plant.k_atg: [110.0, 1000.0, 1.0e4, 1.0e5]
