"""Controller tuning on the simulated machine (``npmdm tune``): tunable controller and
design parameters, training and held-out scenarios on machine models, a robust objective
with constraints, and a reusable controller overlay."""
