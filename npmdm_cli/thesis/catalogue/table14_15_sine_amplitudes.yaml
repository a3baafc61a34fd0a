# Single sine tests of Section 5.1, r = A sin(0.2 pi t) (0.1 Hz), A = 100 nm, 1 um, 1 mm, 4 mm
# (Tables 14 and 15, Figures 28-35). 15 s as the figures (zero velocity at 2.5, 7.5, 12.5 s).
name: table14_15_sine_amplitudes
description: Sine 100 nm - 4 mm at 0.1 Hz, old MRAC / new MRAC / DFMRAC (Section 5.1)
table: "14, 15"
duration_s: 15.0
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
# Metrics from t = 1 s: the sine demands r_dot(0) = 2 pi f A from a stage at rest, a start
# transient (9.6 um at 5 mm, 0.2 Hz) that the machine's tables do not show (Table 4: 1.6 um).
metrics: {window_s: [1.0, null]}
controllers: [old_mrac_machine, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.1}
sweep:
  product:
    reference.amplitude_m: [1.0e-7, 1.0e-6, 1.0e-3, 4.0e-3]
# Signals kept (every 20 samples) for the error, weight, control and adaptive-term figures.
traces: {every: 20, save: true}
