# Friction identification experiment (thesis Chapter 6: "further works should consider
# identification techniques to obtain the real parameters of the friction model"). Not a
# thesis experiment: the layout is ours. PI-SFC with feed-forward drives constant-velocity
# segments up and down at 14 log-spaced speeds from 50 um/s to 4 mm/s; at constant velocity
# the effort k_m k_r u equals c z + d z_dot + F_r(z_dot) (Eq. 1), so the steady-state effort
# traces the Stribeck curve of Eq. (3) in both directions.
#
# * plant.sign: exact. The default atan sign with k_atg = 100 scales the friction below
#   1 cm/s by (2/pi) atan(k_atg v) (0.3 % at 50 um/s): the curve to identify would be the
#   atan's, not Stribeck's. `npmdm identify friction --sign atan --k-atg 100` fits that
#   model instead.
# * stroke 3.75-5.25 mm: with the saturation [-0.4, 0.75] (k_m k_r = 9 N per unit) the
#   Table-10 friction (up to 5 N) can be overcome in both directions only where the spring
#   helps the downward move: c z - F_s >= -3.6 N needs z >= 4 mm, c z + F_s <= 6.75 N needs
#   z <= 5 mm. The stroke is centred on 4.5 mm, where up and down have equal headroom.
# * below about 0.14 mm/s the friction's negative slope ((F_s - F_c) delta / v in the
#   Stribeck range) exceeds the loop's damping and the stage sticks and slips; the
#   estimator rejects those windows (segments.csv says why) and fits the rest.
# * no DOB, no noise: the nominal run. Add `--set sensor.noise_std_m=1e-9` for Section 4.2.
#
#   npmdm run configs/identify_friction.yaml --save-traces
#   npmdm export-trace results/identify_friction/traces/<run_key>.npz --out ident.csv
#   npmdm identify friction ident.csv --parameters table10 --out results/identify_friction/fit
name: identify_friction
description: Stribeck friction identification, constant-velocity segments 50 um/s - 4 mm/s
duration_s: 32.5
plant:
  parameters: table10
  sign: exact
  initial_state: [3.75e-3, 0.0]
  position_bound_m: 0.01
design: {parameters: table1}
dob: {kind: none}
controllers: [pi_sfc]
reference:
  kind: velocity_segments
  v_min_m_s: 5.0e-5
  v_max_m_s: 4.0e-3
  n_levels: 14
  dwell_s: 1.0
  stroke_m: [3.75e-3, 5.25e-3]
  a_max_m_s2: 0.1
  j_max_m_s3: 5.0
  rest_s: 0.2
  start_s: 0.5
traces: {save: true}
