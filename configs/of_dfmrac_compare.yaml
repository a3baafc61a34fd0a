# Not a thesis experiment (not in the catalogue): the thesis's outlook (Ch. 6), built.
# Output-feedback DFMRAC / MRAC (presets of_dfmrac, of_mrac: the observer-based reference
# model of control/observer.py replaces the differentiator of Eq. 4 and x_m) against the
# state-feedback DFMRAC and new MRAC on the differentiator, under the 1 nm sensor noise of
# Section 4.2, on two settings (zip rows):
#   1. Table 3 (Section 4.2): 100 nm sine at 5 rad/s, 4 s, no DOB, whole run evaluated;
#   2. Chapter 5 sine (Section 5.1.2, Tables 8-9): 1 mm at 1 Hz, 12 s, classical DOB at
#      1000 rad/s, metrics from t = 1 s.
# Plant Table 10, design Table 1, PI-SFC + feed-forward (Eq. 31). The velocity-estimate
# noise RMS(v_hat - x2), the true tracking error r - x1 and the control RMS come from the
# traces: python research/probes/observer_compare.py results/of_dfmrac_compare
name: of_dfmrac_compare
description: Output-feedback DFMRAC/MRAC (Riccati observer) vs DFMRAC/new MRAC on Eq. (4), 1 nm noise
duration_s: 4.0
plant: {parameters: table10}
design: {parameters: table1}
feedforward: true
sensor: {noise_std_m: 1.0e-9}
dob: {kind: none, cutoff_rad_s: 1000.0}
metrics: {window_s: [0.0, null]}
controllers:
  - dfmrac
  - of_dfmrac
  # Lavretsky's form: the nominal control on the whole estimate x^ (control/observer.py)
  - {preset: of_dfmrac, name: of_dfmrac_estimate, observer: {feedback: estimate}}
  - new_mrac
  - of_mrac
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
sweep:
  zip:
    reference.amplitude_m: [1.0e-7, 1.0e-3]
    reference.frequency_hz: [0.7957747154594768, 1.0]
    dob.kind: [none, classical]
    duration_s: [4.0, 12.0]
    metrics.window_s: [[0.0, null], [1.0, null]]
traces: {every: 10, save: true}
