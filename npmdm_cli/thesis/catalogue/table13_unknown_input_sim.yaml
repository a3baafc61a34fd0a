# Table 13 (Section 4.3, Appendix A.2): MRAC un and DFMRAC un, same sine and noise as 4.2,
# with PI-SFC + feed-forward ("In all cases, the nominal
# control incorporates the PI-SFC in combination with the feed-forward control", Ch. 4).
# Chapter 4 runs without the DOB (Chapter 5 adds it). True plant: Table 10; design: Table 1.
# 5 rad/s = 0.7957747154594768 Hz.
name: table13_unknown_input_sim
description: Unknown-input-matrix extensions with noise, Section 4.3 (Table 13)
table: "13"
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
  noise_std_m: 1.0e-9  # Section 4.2: mu = 0, sigma^2 = 1e-18 m^2
controllers: [mrac_un, dfmrac_un]
reference:
  kind: sine
  amplitude_m: 1.0e-7
  frequency_hz: 0.7957747154594768
# Signals kept (every 10 samples) for the error, weight, control and adaptive-term figures.
traces: {every: 10, save: true}
