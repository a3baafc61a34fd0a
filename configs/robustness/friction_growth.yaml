# Friction growth (wear). At t = 5 s the Coulomb and static friction of
# Eq. (3) grow by 50 % (F_c 2.5 -> 3.75 N, F_s 5 -> 7.5 N) as a step; the features'
# v_s and delta and every design stay nominal.
name: friction_growth
description: Friction growth, F_c and F_s +50 % at 5 s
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
    - {kind: plant, parameter: friction.coulomb_N, at_s: 5.0, factor: 1.5}
    - {kind: plant, parameter: friction.static_N, at_s: 5.0, factor: 1.5}
