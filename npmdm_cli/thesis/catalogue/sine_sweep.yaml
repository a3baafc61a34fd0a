# Changing sine amplitude test, Section 5.1.1 (Tables 4 and 5, Figures 37-39).
# r(t) = A sin(2 pi 0.2 t), A from 0.05 um to 5000 um (the amplitudes of Table 4).
# Chapter 5 runs every test with the classical DOB on; the true plant is Table 10 with
# sensor noise (Section 4.2's sigma^2 = 1e-18 m^2). The duration (15 s: three periods) follows
# the 15 s tests of Section 5.1 (Figures 29-35 span 15 s).
name: sine_sweep
description: Changing sine amplitude test at 0.2 Hz (Section 5.1.1)
table: "4, 5"
duration_s: 15.0
sample_time_s: 1.0e-4
plant:
  parameters: table10
design:
  parameters: table1
sensor:
  noise_std_m: 1.0e-9
dob:
  kind: classical
  cutoff_rad_s: 1000.0
# The machine ran the old MRAC of [19] (phi = [1, x1, x2], Gamma_old,2): old_mrac_machine.
# Metrics from t = 1 s: the sine demands r_dot(0) = 2 pi f A from a stage at rest, a start
# transient (9.6 um at 5 mm, 0.2 Hz) that the machine's tables do not show (Table 4: 1.6 um).
metrics: {window_s: [1.0, null]}
controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]
reference:
  kind: sine
  amplitude_m: 1.0e-7
  frequency_hz: 0.2
sweep:
  product:
    reference.amplitude_m: [5.0e-8, 1.0e-7, 5.0e-7, 1.0e-6, 5.0e-6, 1.0e-5, 5.0e-5, 1.0e-4, 5.0e-4, 1.0e-3, 5.0e-3]
