# A slow thermal drift of the spring constant (the guiding springs'
# stiffness falls with temperature): c goes from 350 N/m down by 10 % as a linear ramp
# from t = 2 s to t = 14 s. The recovery band is from t = 2 s (the start of the drift).
name: thermal_drift
description: Thermal drift, spring constant -10 % over 12 s
duration_s: 16.0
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
    - {kind: plant, parameter: stiffness_N_per_m, at_s: 2.0, ramp_s: 12.0, factor: 0.9}
