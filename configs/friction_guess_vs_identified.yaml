# "Thesis guess" against "identified" v_s and delta for the friction features of new MRAC
# and DFMRAC (Eq. 46-47). The thesis only guesses v_s = delta = 0.2 (Section 1.4.2,
# Appendix A.1) and asks for identification (Chapter 6). The identified row comes from the
# identification experiment under the Section 4.2 noise:
#
#   npmdm run configs/identify_friction.yaml --set sensor.noise_std_m=1e-9 --out results/ident_noisy
#   npmdm export-trace results/ident_noisy/traces/<run_key>.npz --out ident_noisy.csv
#   npmdm identify friction ident_noisy.csv --parameters table10
#   -> design.friction.stribeck_velocity_m_per_s: 0.187698 (95 % CI 0.1555-0.2199)
#      design.friction.shape_factor: 0.200558 (95 % CI 0.1989-0.2022)
#
# In simulation the plant *is* the guess (Table 10), so this config checks that replacing
# the guess by what the estimator returns under noise changes the tracking little. On the
# machine, put the values of `npmdm identify friction <machine log>` (its overlay.yaml)
# into the second row. Set-up: Table 3 exactly (Section 4.2, sine 100 nm at 5 rad/s, 1 nm
# noise, no DOB, the atan-sign Table-10 plant; its F_c, F_s, v_s, delta are the ones the
# exact-sign identification plant has).
name: friction_guess_vs_identified
description: new MRAC and DFMRAC with the thesis's guessed and the identified v_s, delta
duration_s: 4.0
plant: {parameters: table10}
design: {parameters: table1}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
sweep:
  zip:
    design.friction.stribeck_velocity_m_per_s: [0.2, 0.187698]
    design.friction.shape_factor: [0.2, 0.200558]
