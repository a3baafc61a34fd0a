"""Thesis Table 1, "Parameters of the system. Adapted from [19]": the nominal design model.

The table gives no friction; the design needs none. v_s and delta default to the Table 10
values (the :class:`~npmdm_cli.models.parameters.StribeckFriction` defaults) so that the
controllers' friction features have something to use.
"""

from __future__ import annotations

#: Table 1: mass, stiffness, damping, motor constant and resistance coefficient of Eq. (1)-(2)
#: (the fields of :class:`~npmdm_cli.models.parameters.PlantParameters`, which validates them
#: as :data:`~npmdm_cli.models.parameters.TABLE1`).
VALUES: dict = {
    "mass_kg": 1.875,
    "stiffness_N_per_m": 299.0,
    "damping_N_s_per_m": 10.34,
    "motor_constant_N_per_A": 7.0,
    "resistance_coefficient": 1.0,
}
