"""The numba-free half of the plant of Eq. (1)-(3): matrices, kernel layout, RK4 substeps.

The configuration validates the RK4 substeps (:func:`required_substeps`) and the design
needs the matrices of Eq. (2) (:func:`state_space`); neither may import numba, so they live
here, apart from :mod:`npmdm_cli.models.plant`, the compiled integrator.
"""

from __future__ import annotations

import math

import numpy as np

from npmdm_cli.models.friction import friction_slope_at_zero
from npmdm_cli.models.parameters import PlantParameters

#: Layout of the float vector that carries the plant into the kernel.
(
    P_MASS,
    P_STIFF,
    P_DAMP,
    P_KM,
    P_KR,
    P_FC,
    P_FS,
    P_SIGMA,
    P_VS,
    P_DELTA,
    P_KATG,
    P_SIGN,
    P_FORCE,
) = range(13)
N_PLANT_PARAMS = 13

#: RK4's stability interval on the negative real axis is about 2.785; we keep h*lambda
#: below half of it so that the stiff friction never drives the integrator unstable.
RK4_STABLE_H_LAMBDA = 2.785
SUBSTEP_SAFETY = 0.5


def state_space(p: PlantParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Matrices ``A, B, F, C`` of Eq. (2a)-(2b)."""
    m, c, d = p.mass_kg, p.stiffness_N_per_m, p.damping_N_s_per_m
    a = np.array([[0.0, 1.0], [-c / m, -d / m]])
    b = np.array([[0.0], [p.input_gain]])
    f = np.array([[0.0], [1.0 / m]])
    cmat = np.array([[1.0, 0.0]])
    return a, b, f, cmat


def pack(
    p: PlantParameters, sign_mode: int, k_atg: float, external_force_N: float = 0.0
) -> np.ndarray:
    """Plant parameters as the flat float vector the kernel reads (layout ``P_*``).

    ``external_force_N`` is a constant force on the stage (a weight-compensation error, say),
    not part of the thesis's model; it gives tests a known constant matched uncertainty.
    """
    fr = p.friction
    out = np.empty(N_PLANT_PARAMS)
    out[P_MASS] = p.mass_kg
    out[P_STIFF] = p.stiffness_N_per_m
    out[P_DAMP] = p.damping_N_s_per_m
    out[P_KM] = p.motor_constant_N_per_A
    out[P_KR] = p.resistance_coefficient
    out[P_FC] = fr.coulomb_N
    out[P_FS] = fr.static_N
    out[P_SIGMA] = fr.viscous_N_s_per_m
    out[P_VS] = fr.stribeck_velocity_m_per_s
    out[P_DELTA] = fr.shape_factor
    out[P_KATG] = k_atg
    out[P_SIGN] = float(sign_mode)
    out[P_FORCE] = external_force_N
    return out


def stiffness_eigenvalue(p: PlantParameters, sign_mode: int, k_atg: float) -> float:
    """Largest |eigenvalue| (1/s) of the plant's Jacobian, friction slope included.

    The Jacobian of Eq. (2a) with F_r linearised at v = 0 is ``[[0, 1], [-c/m, -(d+s)/m]]``
    with ``s`` the friction slope; its spectral radius bounds the RK4 step.
    """
    slope = friction_slope_at_zero(
        p.friction.static_N, p.friction.viscous_N_s_per_m, sign_mode, k_atg
    )
    if math.isinf(slope):
        slope = 0.0  # exact sign: discontinuous, not stiff; see required_substeps
    m = p.mass_kg
    jac = np.array([[0.0, 1.0], [-p.stiffness_N_per_m / m, -(p.damping_N_s_per_m + slope) / m]])
    return float(np.max(np.abs(np.linalg.eigvals(jac))))


def required_substeps(
    p: PlantParameters, sign_mode: int, k_atg: float, sample_time_s: float
) -> int:
    """Fewest RK4 substeps per sample that keep ``h |lambda|`` inside the safe region.

    ``n = ceil(Ts |lambda_max| / (0.5 * 2.785))``. With the exact sign the ODE is not stiff
    but discontinuous: RK4 then chatters around v = 0 with an amplitude bounded by
    ``h F_s / m`` and never diverges, so the linear part alone sets ``n``.
    """
    lam = stiffness_eigenvalue(p, sign_mode, k_atg)
    return max(1, math.ceil(sample_time_s * lam / (SUBSTEP_SAFETY * RK4_STABLE_H_LAMBDA)))
