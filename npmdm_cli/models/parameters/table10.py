"""Thesis Table 10, "Parameters of the system for the simulations": the simulated plant.

Table 10 swaps the labels of v_s ("Stribeck velocity delta") and delta ("Stribeck shape
factor v_s"); both values are 0.2, so the swap changes nothing numerically. The viscous
coefficient is printed with unit "N"; we read it as N s/m (it multiplies a velocity).
"""

from __future__ import annotations

#: Table 10: the plant of Eq. (1)-(2) with the Stribeck friction of Eq. (3) (the fields of
#: :class:`~npmdm_cli.models.parameters.PlantParameters`, which validates them as
#: :data:`~npmdm_cli.models.parameters.TABLE10`).
VALUES: dict = {
    "mass_kg": 1.7,
    "stiffness_N_per_m": 350.0,
    "damping_N_s_per_m": 15.0,
    "motor_constant_N_per_A": 7.5,
    "resistance_coefficient": 1.2,
    "friction": {
        "coulomb_N": 2.5,
        "static_N": 5.0,
        "viscous_N_s_per_m": 1.0,
        "stribeck_velocity_m_per_s": 0.2,
        "shape_factor": 0.2,
    },
}
