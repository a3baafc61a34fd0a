# Changing step maximum velocity test, Section 5.2.2 (Tables 18 and 19, Figures 53-55): a
# 10 mm step (0 -> 10 mm) with v_max from 1 to 5 mm/s. "All the maximum velocities can be
# achieved by a step height of 10 mm": the profile's acceleration and jerk limits scale with
# v_max (a ~ v^2, j ~ v^3, limits: scaled), so every step reaches its v_max. Each run lasts
# 1 s before the move, the move, and 2 s after it (duration zipped with v_max).
name: table18_19_velocity_sweep
description: 10 mm step at v_max = 1-5 mm/s (Section 5.2.2)
table: "18, 19"
duration_s: 14.667
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
plant: {parameters: table10, position_bound_m: 0.05}
controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]
reference:
  kind: multi_step
  waypoints_m: [1.0e-2]
  dwell_s: 2.0
  start_s: 1.0
  v_max_m_s: 1.0e-3
  limits: scaled
sweep:
  zip:
    reference.v_max_m_s: [1.0e-3, 1.5e-3, 2.0e-3, 2.5e-3, 3.0e-3, 3.5e-3, 4.0e-3, 4.5e-3, 5.0e-3]
    duration_s: [14.667, 10.778, 8.833, 7.667, 6.889, 6.333, 5.917, 5.593, 5.333]
