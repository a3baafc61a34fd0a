# Figure 60 (Chapter 6 outlook): DFMRAC with the classical DOB vs the simple noise-reduction
# DOB (SNR-DOB of Figure 59; thesis: max error 40.24 vs 27.22 nm, RMSE 7.33 vs 5.83 nm).
# Chapter-5 set-up: Table-10 plant, Table-1 design, 1 nm sensor noise, w_c = 1000 rad/s.
# The thesis gives no reference for Figure 60. We take the 1 mm sine at 0.1 Hz of Section
# 5.1 (r = 1 sin(0.2 pi t) mm, 15 s): its DFMRAC RMSE with the DOB (Table 15: 7.361 nm) is
# the one closest to Figure 60's 7.33 nm (and its max error, Table 14: 34.27 nm, to 40.24).
# The first second (the start-up transient of a sine that starts at full velocity, ~860 nm)
# is left out of the metrics. The SNR-DOB's structure is our reconstruction (Q_n, Q_d are
# the thesis's; see estimators.snr_dob_ss). Not a table: `table` stays unset.
# Note: sweeping dob.kind changes the scenario hash, so the two kinds see different noise
# realisations (same statistics).
name: snr_dob_fig60
description: DFMRAC with classical DOB vs SNR-DOB, 1 mm sine at 0.1 Hz (Figure 60)
duration_s: 15.0
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
controllers: [dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-3, frequency_hz: 0.1}
metrics: {window_s: [1.0, null], position: measured}
sweep:
  product:
    dob.kind: [classical, snr]
