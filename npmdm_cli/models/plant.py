"""The NPMDM vertical axis as a mass-spring-damper with Stribeck friction (Eq. 1-3).

State ``x = [z, z_dot]`` (m, m/s). The input ``u`` is the dSPACE output (unitless, the
current is ``k_r u``); it is held constant over each sample (zero-order hold) and the ODE is
integrated with classic RK4 in ``substeps`` equal steps per sample.

This module is the compiled integrator; the matrices, the kernel's float-vector layout and
the substep rule are numba-free in :mod:`npmdm_cli.models.plant_setup`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from npmdm_cli.models.friction import stribeck_force
from npmdm_cli.models.plant_setup import (
    P_DAMP,
    P_DELTA,
    P_FC,
    P_FORCE,
    P_FS,
    P_KATG,
    P_KM,
    P_KR,
    P_MASS,
    P_SIGMA,
    P_SIGN,
    P_STIFF,
    P_VS,
)
from npmdm_cli.util.jit import compile_kernel_functions

compile_kernel_functions()  # stribeck_force (Eq. 3) is a kernel function: compile it first


@njit(cache=True, error_model="numpy", inline="always")  # the hot path of every run
def acceleration(x1: float, x2: float, u: float, pp: np.ndarray) -> float:
    """``z_ddot`` of Eq. (1): ``(k_m k_r u - c z - d z_dot - F_r(z_dot) + F_ext) / m``."""
    fr = stribeck_force(
        x2, pp[P_FC], pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG]
    )
    return (pp[P_KM] * pp[P_KR] * u - pp[P_STIFF] * x1 - pp[P_DAMP] * x2 - fr + pp[P_FORCE]) / pp[
        P_MASS
    ]


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


__all__ = ["acceleration", "rk4_hold", "simulate_open_loop"]
