# Reduced adaptive controllers, Section 5.1.1 (Figure 42): without u_ad,1 and u_ad,2 (the
# x1 and x2 features), on the 5 mm, 0.2 Hz sine of the changing-amplitude test. The thesis
# finds that "the performance of the new controllers is not affected".
name: reduced_sine_5mm
description: Full against reduced new MRAC and DFMRAC, 5 mm sine at 0.2 Hz (Figure 42)
duration_s: 15.0
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
# Metrics from t = 1 s: the sine demands r_dot(0) = 2 pi f A from a stage at rest, a start
# transient (9.6 um at 5 mm, 0.2 Hz) that the machine's tables do not show (Table 4: 1.6 um).
metrics: {window_s: [1.0, null]}
controllers: [new_mrac, new_mrac_reduced, dfmrac, dfmrac_reduced]
reference: {kind: sine, amplitude_m: 5.0e-3, frequency_hz: 0.2}
