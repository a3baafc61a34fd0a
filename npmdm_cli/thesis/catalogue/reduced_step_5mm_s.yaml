# Reduced adaptive controllers, Section 5.2.2 (Figure 57): the 10 mm step at 5 mm/s of the
# changing velocity test (see table18_19_velocity_sweep.yaml).
name: reduced_step_5mm_s
description: Full against reduced new MRAC and DFMRAC, 10 mm step at 5 mm/s (Figure 57)
duration_s: 5.333
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
controllers: [new_mrac, new_mrac_reduced, dfmrac, dfmrac_reduced]
reference:
  kind: multi_step
  waypoints_m: [1.0e-2]
  dwell_s: 2.0
  start_s: 1.0
  v_max_m_s: 5.0e-3
  limits: scaled
