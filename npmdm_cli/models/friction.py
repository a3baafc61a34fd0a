"""Stribeck friction (Eq. 3) and its regressor features (Eq. 46-47).

The functions are ``@kernel_function``\\ s (:mod:`npmdm_cli.util.jit`): plain
functions of floats until a numba module (the engine, :mod:`npmdm_cli.models.plant`)
compiles them, so that the configuration, which needs :func:`sign_code`, never imports
numba. The kernel calls the compiled versions in its hot loop; from Python they work either
way, with the same numbers.
"""

from __future__ import annotations

import math

import numpy as np

from npmdm_cli.util.jit import kernel_function

#: ``sign_mode`` codes shared by the plant and the controllers' features.
SIGN_EXACT = 0
SIGN_ATAN = 1


def sign_code(name: str) -> int:
    """The ``sign_mode`` code of a config's ``sign: exact | atan`` (ValueError otherwise)."""
    codes = {"exact": SIGN_EXACT, "atan": SIGN_ATAN}
    if name not in codes:
        raise ValueError(f"unknown sign {name!r}; choose from {sorted(codes)}")
    return codes[name]


@kernel_function
def sign_approx(v: float, sign_mode: int, k_atg: float) -> float:
    """Sign of ``v``, exact or as ``(2/pi) atan(k_atg v)`` (Section 1.4.2, Figure 4).

    The thesis replaces sign(x2) by atan(k_atg x2) but gives no k_atg and no scale; the
    factor 2/pi makes the approximation tend to +-1 like the sign it replaces.
    """
    if sign_mode == SIGN_EXACT:
        if v > 0.0:
            return 1.0
        if v < 0.0:
            return -1.0
        return 0.0
    return 0.6366197723675814 * math.atan(k_atg * v)


@kernel_function
def stribeck_shape(v: float, v_s: float, delta: float) -> float:
    """``exp(-|v / v_s|^delta)``, the Stribeck decay shared by Eq. (3), (46) and (47)."""
    return math.exp(-(abs(v / v_s) ** delta))


@kernel_function(inline=False)
def stribeck_force(
    v: float,
    coulomb: float,
    static: float,
    viscous: float,
    v_s: float,
    delta: float,
    sign_mode: int,
    k_atg: float,
) -> float:
    """Friction force F_r(v) of Eq. (3) in newtons."""
    g = stribeck_shape(v, v_s, delta)
    return (coulomb + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) + viscous * v


def friction_slope_at_zero(static: float, viscous: float, sign_mode: int, k_atg: float) -> float:
    """Largest slope dF_r/dv of Eq. (3), reached at v = 0 (N s/m).

    For the atan sign the slope at rest is ``F_s (2/pi) k_atg + sigma``; it sets the
    stiffness of the plant's ODE. The exact sign has an infinite slope (returns inf).
    """
    if sign_mode == SIGN_EXACT:
        return math.inf
    return static * (2.0 / math.pi) * k_atg + viscous


@kernel_function(inline=False)
def stribeck_force_array(
    v: np.ndarray,
    coulomb: float,
    static: float,
    viscous: float,
    v_s: float,
    delta: float,
    sign_mode: int,
    k_atg: float,
) -> np.ndarray:
    """:func:`stribeck_force` over an array of velocities (for traces and plots)."""
    out = np.empty(v.shape[0])
    for i in range(v.shape[0]):
        out[i] = stribeck_force(v[i], coulomb, static, viscous, v_s, delta, sign_mode, k_atg)
    return out
