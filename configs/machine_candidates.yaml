# Every model-extension candidate on the Chapter-5 sine sweeps (Tables 6-9), so
# that each candidate's signature can be seen next to the thesis model ("baseline").
# Set-up of table06_07_sine_frequency_100nm.yaml and table08_09_sine_frequency_1mm.yaml
# (Table-10 plant, 1 nm noise, classical DOB, 12 s, metrics from 1 s), at 100 nm and 1 mm.
# The zip rows are the candidates; `description` labels them in runs.csv. Values are the
# research notes' (research/machine/FINDINGS.md §4, §7). Signatures to look for:
# (a) PI-SFC RMSE ~ c rms(r_ddot) with c ~ 1.4e-4 s^2 (machine: 236 nm at 1 mm, 0.25 Hz;
# 14.6 um at 2 Hz), (b) the omega^2 law, (c) the adaptive columns ~10-60x below PI-SFC,
# (d) Table 7's 2-3x excess at 100 nm, 1-2 Hz. Only `feedforward_offset` (not physics: an
# implementation-mismatch hypothesis) gives (a)-(c); LuGre's pre-sliding spring gives (d).
name: machine_candidates
description: Model-extension candidates on the 100 nm and 1 mm sine sweeps
table: "6, 7, 8, 9"
duration_s: 12.0
plant: {parameters: table10}
design: {parameters: table1}
sensor: {noise_std_m: 1.0e-9}
dob: {kind: classical, cutoff_rad_s: 1000.0}
metrics: {window_s: [1.0, null]}
controllers: [pi_sfc, old_mrac_machine, new_mrac, mrac_un, dfmrac, dfmrac_un]
reference: {kind: sine, amplitude_m: 1.0e-3, frequency_hz: 0.25}
sweep:
  product:
    reference.amplitude_m: [1.0e-7, 1.0e-3]
    reference.frequency_hz: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
  zip:
    description: [baseline, lugre, actuator, position_force, two_mass, sensor, dob_nominal, feedforward_offset]
    # LuGre (Canudas de Wit et al. 1995) on Eq. 3: sigma0 = 2e6 N/m (fits Table 7), sigma1 = 1e3.
    # LuGre has true stiction: with Table 10's F_s = 5 N the stage cannot break away downwards
    # (the saturation gives -0.4 k_m k_r = -3.6 N), and the 1 mm runs stick at the first top
    # (RMSE 1.2 mm); this row uses F_s = 3 N.
    plant.friction_model: [stribeck, lugre, stribeck, stribeck, stribeck, stribeck, stribeck, stribeck]
    plant.friction.static_N: [5.0, 3.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
    # amplifier lag 1 ms, gain 10 % low, and a 2-sample transport delay
    plant.actuator:
      - {}
      - {}
      - {time_constant_s: 1.0e-3, gain_scale: 0.9}
      - {}
      - {}
      - {}
      - {}
      - {}
    plant.input_delay_samples: [0, 0, 2, 0, 0, 0, 0, 0]
    # a cable/flexure of 1000 N/m (F_x = -1000 x); the research notes' 3000 N/m saturates the
    # actuator at 1 mm from 1 Hz on (3.35 N of spring plus friction against -3.6 N)
    plant.position_force_N_per_m_k: [[], [], [], [0.0, -1000.0], [], [], [], []]
    # a 0.5 kg measured body on a 1e7 N/m coupling: an 850 Hz mode (below ~600 Hz the DOB
    # loop is unstable, research notes §4 row 4)
    plant.two_mass:
      - null
      - null
      - null
      - null
      - {measured_mass_kg: 0.5, stiffness_N_per_m: 1.0e7, damping_N_s_per_m: 30.0}
      - null
      - null
      - null
    # first-order Gauss-Markov noise (same 1 nm) with 1 ms correlation, 1 nm periodic error
    sensor.correlation_time_s: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0e-3, 0.0, 0.0]
    sensor.periodic_error:
      - {}
      - {}
      - {}
      - {}
      - {}
      - {amplitude_m: 1.0e-9, period_m: 316.5e-9}
      - {}
      - {}
    # the DOB's P_n from Table 10 (the true plant) instead of the design's Table 1
    dob.nominal: [{}, {}, {}, {}, {}, {}, {parameters: table10}, {}]
    # NOT physics: the two-implementation hypothesis H3 of the research notes (§5b):
    # baseline controllers with a velocity feed-forward mismatch dv = 280 u s/m, the new
    # controllers without the spring term of Eq. 26 (dp = -c/g = -42.714 u/m)
    controller_defaults:
      - {}
      - {}
      - {}
      - {}
      - {}
      - {}
      - {}
      - pi_sfc: {feedforward_offset: [0.0, 280.0, 0.0]}
        old_mrac_machine: {feedforward_offset: [0.0, 280.0, 0.0]}
        new_mrac: {feedforward_offset: [-42.714, 0.0, 0.0]}
        mrac_un: {feedforward_offset: [-42.714, 0.0, 0.0]}
        dfmrac: {feedforward_offset: [-42.714, 0.0, 0.0]}
        dfmrac_un: {feedforward_offset: [-42.714, 0.0, 0.0]}
