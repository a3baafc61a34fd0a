# Table 2 (Section 4.1): r(t) = 100 sin(5 t) nm, noise-free simulation, 4 s,
# old MRAC / new MRAC / DFMRAC with PI-SFC + feed-forward ("In all cases, the nominal
# control incorporates the PI-SFC in combination with the feed-forward control", Ch. 4).
# Chapter 4 runs without the DOB (Chapter 5 adds it). True plant: Table 10; design: Table 1.
# 5 rad/s = 0.7957747154594768 Hz.
name: table02_sine_sim
description: Sine simulation of Section 4.1 (Table 2)
table: "2"
duration_s: 4.0
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
sample_time_s: 1.0e-4
plant:
  parameters: table10
design:
  parameters: table1
feedforward: true
dob:
  kind: none
sensor:
  noise_std_m: 0.0
controllers: [old_mrac, new_mrac, dfmrac]
reference:
  kind: sine
  amplitude_m: 1.0e-7
  frequency_hz: 0.7957747154594768
# Signals kept (every 10 samples) for the error, weight, control and adaptive-term figures.
traces: {every: 10, save: true}
