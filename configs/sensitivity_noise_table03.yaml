# Sensitivity of the Table 3 set-up (Section 4.2) to the sensor noise level and the
# differentiator cut-off. The thesis states sigma^2 = 1e-18 m^2 (sigma = 1 nm) but reports
# RMSE ~3.3 nm and maximum ~12.5 nm, which white noise of 1 nm cannot produce when the error
# is r - y (RMSE ~1.0 nm); this study shows the noise level the published values imply.
name: sensitivity_noise_table03
description: Table 3 set-up against noise level and differentiator cut-off
table: "3"
duration_s: 4.0
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [old_mrac, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
sweep:
  product:
    sensor.noise_std_m: [1.0e-9, 2.0e-9, 3.0e-9, 3.3e-9, 4.0e-9]
    estimator.cutoff_hz: [159.15, 1000.0]
