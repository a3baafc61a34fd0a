# The thesis's own simulation: fit the Simulink model's unknowns to the
# simulated results of Chapter 4 (Tables 2, 3), Appendix A.2 (Table 13) and Figure 60
# (DFMRAC with the classical DOB 40.24 / 7.33 nm, with the SNR-DOB 27.22 / 5.83 nm).
# Hold-out: every machine cell (Tables 4-9, 14-19): does that model explain Chapter 5?
# The noise level is free only where Section 4.2 adds noise (Tables 3, 13, Figure 60);
# Table 2 stays noise-free. With today's knobs only; the physics extensions come later.
# The differentiator reading (Eq. 4, Section 1.4.2 gives "1000": Hz here, the default, or
# rad/s = 159 Hz) is free as estimator.cutoff_hz in [100, 2000] Hz.
# Starts: a first run with the three other parameters at 1 nm / 100 / 1000 rad/s (40
# evaluations, objective 0.0178: 3.74 nm, 115, 462 rad/s) gave the initial values below.
# Run:   npmdm calibrate configs/calibration/thesis_simulation.yaml --jobs 2
name: thesis_simulation
description: The thesis's Simulink model; noise level, k_atg, differentiator and DOB cutoffs fitted to Tables 2, 3, 13 and Figure 60
protocol: thesis_simulation
parameters:
  sensor.noise_std_m:
    bounds: [2.0e-10, 5.0e-9]
    scale: log
    initial: 3.74e-9
    only: [table03_noise_sim, table13_unknown_input_sim, snr_dob_fig60]
  plant.k_atg: {bounds: [30.0, 1000.0], scale: log, initial: 115.0}
  estimator.cutoff_hz: {bounds: [100.0, 2000.0], scale: log, initial: 1000.0}
  dob.cutoff_rad_s:
    bounds: [100.0, 3000.0]
    scale: log
    initial: 462.0
    only: [snr_dob_fig60]
experiments:
  - {config: table02_sine_sim, tables: [2], controllers: [old_mrac, new_mrac, dfmrac]}
  - {config: table03_noise_sim, tables: [3], controllers: [old_mrac, new_mrac, dfmrac]}
  - {config: table13_unknown_input_sim, tables: [13], controllers: [mrac_un, dfmrac_un]}
  - {config: snr_dob_fig60, tables: [fig60], controllers: [dfmrac]}
optimiser: {method: least_squares, starts: 2, max_evaluations: 40, seed: 0, fd_step: 0.05}
identifiability: {jacobian: true, profile_points: 0}
overlay: ../machine/thesis_simulation.yaml
