# Sensor faults. At t = 4 s a 5 ms burst of 50 nm outliers (random sign,
# 50 samples, added to the 1 nm noise); at t = 7 s the interferometer drops out for 10
# samples (1 ms) and the controller gets its last reading. Recovery columns: the burst
# (peak_error_after_nm, recovery_time_s) and the dropout (event2_*).
name: sensor_faults
description: Sensor outlier burst at 4 s and a 10-sample dropout at 7 s
duration_s: 10.0
sample_time_s: 1.0e-4
# Section 4.2 set-up (Table-10 plant, Table-1 design, 1 nm white noise, no DOB) on a faster
# sine (100 um at 1 Hz: 0.63 mm/s, 3.9 mm/s^2) so that inertia and friction both matter.
# The error is the true stage error r - x1 (metrics.position: true), so that a sensor fault
# is judged by what the stage does, not by what the faulty sensor reads.
metrics: {window_s: [1.0, null], position: "true"}
plant: {parameters: table10}
design: {parameters: table1}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [pi_sfc, new_mrac, dfmrac, sigma_mrac, e_mrac, proj_mrac, deadzone_mrac]
reference: {kind: sine, amplitude_m: 1.0e-4, frequency_hz: 1.0}
traces: {every: 10, save: true}
scenario:
  events:
    - {kind: outliers, at_s: 4.0, duration_s: 0.005, amplitude_m: 5.0e-8}
    - {kind: dropout, at_s: 7.0, samples: 10}
