# Multi-step test, Section 5.2.1 (Table 16/17 row "Multi-step", Figures 51-52, 81). The
# thesis gives no waypoints; we take 1 mm -> 2 mm -> -1 mm -> 0 with 2 s dwells, starting at
# 1 mm (as the thesis says: not at zero, and reaching negative positions) so that the 3 mm
# move reaches v_max = 1 mm/s at ~9.4 s and cruises to ~10.8 s (thesis: ~10 s to 11.5 s).
# The stage starts at rest at 1 mm (filters and DOB at rest there); the first second (the
# integrator taking over the spring force: a 38 nm transient) is left out of the metrics.
name: table16_17_multi_step
description: Multi-step reference through negative positions (Section 5.2.1)
table: "16, 17"
duration_s: 20.0
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
plant: {parameters: table10, initial_state: [1.0e-3, 0.0]}
controllers: [old_mrac_machine, new_mrac, dfmrac]
reference:
  kind: multi_step
  initial_m: 1.0e-3
  start_s: 3.0
  waypoints_m: [2.0e-3, -1.0e-3, 0.0]
  dwell_s: 2.0
  v_max_m_s: 1.0e-3
metrics: {window_s: [1.0, null]}
# Signals kept (every 20 samples) for the error, weight, control and adaptive-term figures.
traces: {every: 20, save: true}
