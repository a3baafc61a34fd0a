# The thesis's central claim (Sections 3.1, 4.1-4.2; Figures 11-13, 17-19, 30-32): with sensor
# noise, the integral MRAC weights W_1, W_2 keep growing (parameter drift) while the
# derivative-free weights stay within a bound reached early. Five simulated minutes of the
# Section 4.2 set-up (100 nm sine at 5 rad/s, sigma = 1 nm); traces are kept every 10 ms.
# Run with --save-traces and `npmdm report` to see the weights.
name: weight_drift
description: Weight drift of MRAC against DFMRAC over five noisy minutes
duration_s: 300.0
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [old_mrac, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
traces: {every: 100, save: true}
