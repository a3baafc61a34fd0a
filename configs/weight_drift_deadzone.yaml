# Not a thesis experiment (not in the catalogue): the weight-drift set-up of
# configs/weight_drift.yaml (Section 4.2: Table-10 plant, 100 nm sine at 5 rad/s, 1 nm noise,
# five minutes) with the dead-zone modification (Narendra & Annaswamy 1989; Lavretsky & Wise
# 2013, Ch. 11) next to the integral and derivative-free laws. deadzone_mrac is the new
# MRAC's features and gains with adaptation stopped while |s| <= e0 (default 8e-8, 6.4 std
# of s under this noise); deadzone_mrac_3sigma narrows the zone to 3 std. The sweep adds a
# constant 0.05 N force on the stage, a real matched uncertainty that the laws must learn.
# Run with --save-traces and `npmdm report` to see the weights.
name: weight_drift_deadzone
description: Weight drift of MRAC, dead-zone MRAC and DFMRAC over five noisy minutes
duration_s: 300.0
plant: {parameters: table10}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers:
  - new_mrac
  - deadzone_mrac
  - {preset: deadzone_mrac, name: deadzone_mrac_3sigma, e0: 4.0e-8}
  - dfmrac
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
sweep:
  product:
    plant.external_force_N: [0.0, 0.05]
traces: {every: 100, save: true}
