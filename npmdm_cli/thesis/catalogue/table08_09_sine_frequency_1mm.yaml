# Changing sine frequency test at 1 mm amplitude, Section 5.1.2 (Tables 8 and 9,
# Figures 45-47). Chapter 5 set-up: Table-10 plant, sensor noise, classical DOB on.
# Duration: 12 s for every frequency (three periods of the slowest, 0.25 Hz); the thesis
# does not give the test length.
name: table08_09_sine_frequency_1mm
description: Sine 1 mm at 0.25-2 Hz (Section 5.1.2)
table: "8, 9"
duration_s: 12.0
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
# Metrics from t = 1 s: the sine demands r_dot(0) = 2 pi f A from a stage at rest, a start
# transient (9.6 um at 5 mm, 0.2 Hz) that the machine's tables do not show (Table 4: 1.6 um).
metrics: {window_s: [1.0, null]}
controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]
reference: {kind: sine, amplitude_m: 1.0e-3, frequency_hz: 0.25}
sweep:
  product:
    reference.frequency_hz: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
