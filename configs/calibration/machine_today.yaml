# First calibration of the machine protocol with the knobs the kernel has today (issue 9):
# sensor noise (Section 4.2 gives 1 nm; the machine's noise floor at <= 1 um is 0.43-0.6 nm
# RMSE, Tables 5 and 7), the DOB cutoff (Section 1.4.7: 1000 rad/s), and the steepness
# k_atg of the atan sign approximation (Section 1.4.2 gives none; default 100).
# Training cells: the PI-SFC and old MRAC columns of Tables 4-9 (protocol "machine",
# enforced in npmdm_cli/calibration/protocol.py); everything else is held out.
# Run:   npmdm calibrate configs/calibration/machine_today.yaml --jobs 2
# Check: npmdm calibrate configs/calibration/machine_today.yaml --check
name: machine_today
description: Today's knobs (noise, DOB cutoff, k_atg) fitted to the PI-SFC / old MRAC cells
protocol: machine
parameters:
  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 5.0e-10}
  dob.cutoff_rad_s: {bounds: [100.0, 3000.0], scale: log, initial: 1000.0}
  plant.k_atg: {bounds: [30.0, 1000.0], scale: log, initial: 100.0}
experiments:
  - config: sine_sweep
    tables: [4, 5]
    controllers: [pi_sfc, old_mrac_machine]
  - config: table06_07_sine_frequency_100nm
    tables: [6, 7]
    controllers: [pi_sfc, old_mrac_machine]
  - config: table08_09_sine_frequency_1mm
    tables: [8, 9]
    controllers: [pi_sfc, old_mrac_machine]
objective:
  failed_penalty_log10: 3.0
optimiser:
  method: least_squares
  starts: 2
  max_evaluations: 40
  seed: 0
  fd_step: 0.05
identifiability:
  jacobian: true
  profile_points: 0
