name: val
duration_s: 4.0
plant: {parameters: table10, friction: {coulomb_N: 0, static_N: 0, viscous_N_s_per_m: 1.0}}
design: {parameters: table1}
sensor: {noise_std_m: 0}
dob: {kind: classical, cutoff_rad_s: 1000.0}
metrics: {window_s: [2.0, null]}
controllers: [pi_sfc, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-3, frequency_hz: 1.0}
sweep:
  product:
    dob.kind: [classical, none]
