"""The forces the saturated actuator can give and a reference asks for (Eq. 1, Section 1.4.1).

Plain numbers of the true plant; the rules that turn them into config errors are
:func:`npmdm_cli.config.references.reference_problem`.
"""

from __future__ import annotations

import math

from npmdm_cli.models.parameters import PlantParameters

__all__ = ["actuator_range_N", "holding_force_N", "sine_force_swing_N"]


def actuator_range_N(
    plant: PlantParameters, saturation: tuple[float, float]
) -> tuple[float, float]:
    """``k_m k_r [u_min, u_max]`` [N]: the force of the saturated actuator (Section 1.4.1)."""
    gain = plant.motor_constant_N_per_A * plant.resistance_coefficient
    low, high = saturation
    return gain * low, gain * high


def holding_force_N(plant: PlantParameters, external_force_N: float, position_m: float) -> float:
    """Force [N] that holds the stage at rest at ``position_m``: ``c z - F_ext`` of Eq. (1)."""
    return plant.stiffness_N_per_m * position_m - external_force_N


def sine_force_swing_N(plant: PlantParameters, amplitude_m: float, frequency_hz: float) -> float:
    """Amplitude [N] of the force a sine asks for: ``A |c - m w^2 + j d w|`` (Eq. 1, linear part)."""
    w = 2 * math.pi * frequency_hz
    return amplitude_m * math.hypot(
        plant.stiffness_N_per_m - plant.mass_kg * w * w, plant.damping_N_s_per_m * w
    )
