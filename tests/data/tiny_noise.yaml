name: tiny_noise
table: "3"
duration_s: 0.3
plant: {parameters: table10}
design: {parameters: table1}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [old_mrac, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
