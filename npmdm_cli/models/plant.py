"""The NPMDM vertical axis as a mass-spring-damper with Stribeck friction (Eq. 1-3).

State ``x = [z, z_dot]`` (m, m/s). The input ``u`` is the dSPACE output (unitless, the
current is ``k_r u``); it is held constant over each sample (zero-order hold) and the ODE is
integrated with classic RK4 in ``substeps`` equal steps per sample.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from npmdm_cli.models.friction import SIGN_EXACT, friction_slope_at_zero, stribeck_force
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


@njit(cache=True, inline="always")
def acceleration(x1: float, x2: float, u: float, pp: np.ndarray) -> float:
    """``z_ddot`` of Eq. (1): ``(k_m k_r u - c z - d z_dot - F_r(z_dot) + F_ext) / m``."""
    fr = stribeck_force(
        x2, pp[P_FC], pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG]
    )
    return (pp[P_KM] * pp[P_KR] * u - pp[P_STIFF] * x1 - pp[P_DAMP] * x2 - fr + pp[P_FORCE]) / pp[
        P_MASS
    ]


@njit(cache=True)
def rk4_hold(x: np.ndarray, u: float, pp: np.ndarray, dt: float, substeps: int) -> None:
    """Advance ``x`` in place over ``dt`` with ``u`` held (ZOH), by ``substeps`` RK4 steps."""
    h = dt / substeps
    x1 = x[0]
    x2 = x[1]
    for _ in range(substeps):
        k1x = x2
        k1v = acceleration(x1, x2, u, pp)
        k2x = x2 + 0.5 * h * k1v
        k2v = acceleration(x1 + 0.5 * h * k1x, k2x, u, pp)
        k3x = x2 + 0.5 * h * k2v
        k3v = acceleration(x1 + 0.5 * h * k2x, k3x, u, pp)
        k4x = x2 + h * k3v
        k4v = acceleration(x1 + h * k3x, k4x, u, pp)
        x1 += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        x2 += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    x[0] = x1
    x[1] = x2


@njit(cache=True)
def simulate_open_loop(
    x0: np.ndarray, u: np.ndarray, pp: np.ndarray, dt: float, substeps: int
) -> np.ndarray:
    """States at every sample for a held input sequence ``u`` (open loop, for checks)."""
    n = u.shape[0]
    out = np.empty((n + 1, 2))
    x = x0.copy()
    out[0] = x
    for k in range(n):
        rk4_hold(x, u[k], pp, dt, substeps)
        out[k + 1] = x
    return out


__all__ = [
    "SIGN_EXACT",
    "acceleration",
    "pack",
    "required_substeps",
    "rk4_hold",
    "simulate_open_loop",
    "state_space",
    "stiffness_eigenvalue",
]
