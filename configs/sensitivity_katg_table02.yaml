# Sensitivity of the Table 2 set-up (Section 4.1) to k_atg, the sign approximation's gain
# atan(k_atg x2) that the thesis uses but does not give (Section 1.4.2). This study is how the
# default k_atg = 120 s/m was chosen; see README "Reproducing the thesis".
name: sensitivity_katg_table02
description: Table 2 set-up against the undocumented k_atg
table: "2"
duration_s: 4.0
# The whole run is evaluated, the start included (the window this table was computed with,
# pinned: the default window leaves out the first second).
metrics: {window_s: [0.0, null]}
plant: {parameters: table10}
dob: {kind: none}
controllers: [old_mrac, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
sweep:
  product:
    plant.k_atg: [1.0, 10.0, 30.0, 60.0, 80.0, 100.0, 110.0, 120.0, 150.0, 200.0, 300.0, 1000.0, 1.0e4]
