# Double steps of 10 um and 1 mm with v_max = 1 mm/s, Section 5.2 (Tables 16 and 17 rows
# 1-2, Figures 48-50). Profile: jerk-limited, the default limits of models/references/moves.py
# chosen to meet Section 5.2's peak velocities (10 um: < 0.05 mm/s; 1 mm: < 0.75 mm/s). Start
# after 0.5 s, dwell 2 s at the top and at the end; 10 s covers both heights.
name: table16_17_double_steps
description: Double steps of 10 um and 1 mm at v_max = 1 mm/s (Section 5.2)
table: "16, 17"
duration_s: 10.0
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
controllers: [old_mrac_machine, new_mrac, dfmrac]
reference: {kind: double_step, height_m: 1.0e-5, dwell_s: 2.0, v_max_m_s: 1.0e-3, start_s: 0.5}
sweep:
  product:
    reference.height_m: [1.0e-5, 1.0e-3]
# Signals kept (every 20 samples) for the error, weight, control and adaptive-term figures.
traces: {every: 20, save: true}
