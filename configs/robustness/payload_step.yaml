# A payload step. At t = 5 s the moving mass grows by 20 % (1.7 -> 2.04 kg);
# the controllers keep their nominal design (Table 1). Only the inertia changes here (the
# vertical axis's weight compensation is assumed to carry the payload's weight; schedule an
# external_force_N event to model an uncompensated weight).
name: payload_step
description: Payload step, mass +20 % at 5 s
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
    - {kind: plant, parameter: mass_kg, at_s: 5.0, factor: 1.2}
