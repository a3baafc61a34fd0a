"""The pieces of the pure-Python twin (``python_loop.py``) that its loop calls per sample.

The codes of the registries (copied, checked against them by
``tests/benchmarks/test_bench.py``), the plant of Eq. (1)-(3) with RK4 under ZOH as
``models/plant.py`` and ``models/friction.py``, the machine extensions
(``models/extended_plant.py``: LuGre, actuator lag, position force, two-mass structure; the
exponential LuGre step), the sensor's periodic error, the features (Eq. 39, 46-47, 77, 135,
184, 187), the projection operator, the DOB at rest and the scenario's scheduled
parameters: the same arithmetic in the same order as the kernel, in plain Python.

Not part of the package: ``python_loop.py`` loads this file from beside it.
"""

from __future__ import annotations

import math

# Codes copied from npmdm_cli.control.{features,laws,dob}, engine.codes, models.plant and
# models.friction (tests/benchmarks/test_bench.py checks them against the registries).
F_X1, F_X2, F_ONE, F_BETA4, F_BETA5, F_X1SQ, F_X2SQ, F_X1X2, F_UN, F_XI, F_R, F_RD, F_RDD = range(
    13
)
LAW_NONE, LAW_INTEGRAL, LAW_DERIVATIVE_FREE, LAW_SIGMA, LAW_E_MOD, LAW_PROJECTION = range(6)
LAW_DEAD_ZONE = 6
DOB_NONE, DOB_CLASSICAL, DOB_SNR = range(3)
STATUS_OK, STATUS_NONFINITE, STATUS_BOUND, STATUS_BAD_CODE, STATUS_BAD_SHAPE = range(5)
P_MASS, P_STIFF, P_DAMP, P_KM, P_KR, P_FC, P_FS, P_SIGMA, P_VS, P_DELTA, P_KATG, P_SIGN = range(12)
P_FORCE = 12
SIGN_EXACT = 0
N_TRACE = 18
OBSERVER_NONE, OBSERVER_RICCATI, OBSERVER_VELOCITY = range(3)  # control.observer
AW_NONE, AW_CLAMP, AW_BACK_CALCULATION = range(3)  # control.anti_windup


def sign_approx(v, sign_mode, k_atg):
    if sign_mode == SIGN_EXACT:
        if v > 0.0:
            return 1.0
        if v < 0.0:
            return -1.0
        return 0.0
    return 0.6366197723675814 * math.atan(k_atg * v)


def stribeck_shape(v, v_s, delta):
    return math.exp(-(abs(v / v_s) ** delta))


def stribeck_force(v, coulomb, static, viscous, v_s, delta, sign_mode, k_atg):
    g = stribeck_shape(v, v_s, delta)
    return (coulomb + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) + viscous * v


def acceleration(x1, x2, u, pp):
    fr = stribeck_force(
        x2, pp[P_FC], pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG]
    )
    return (pp[P_KM] * pp[P_KR] * u - pp[P_STIFF] * x1 - pp[P_DAMP] * x2 - fr + pp[P_FORCE]) / pp[
        P_MASS
    ]


def rk4_hold(x1, x2, u, pp, dt, substeps):
    """One sample of the ZOH plant; returns the new ``(x1, x2)``."""
    h = dt / substeps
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
    return x1, x2


# The machine extensions (npmdm_cli.models.extended_plant, lugre, actuator, position_force,
# structure, sensor), same arithmetic in the same order
E_LUGRE, E_S0, E_S1, E_S2, E_ACT_TAU, E_ACT_GAIN, E_TWO_MASS, E_M1, E_M2 = range(9)
E_K12, E_D12, E_POLY_N, E_POLY0 = range(9, 13)
N_EXT_PARAMS = 18
X_POS2 = 4


def stribeck_level(v, coulomb, static, v_s, delta):
    return coulomb + (static - coulomb) * stribeck_shape(v, v_s, delta)


def ext_rates(x1, v1, z, cur, x2, v2, u, pp, pe):
    tau = pe[E_ACT_TAU]
    if tau > 0.0:
        dcur = (u - cur) / tau
        drive = cur
    else:
        dcur = 0.0
        drive = u
    f = pp[P_KM] * pp[P_KR] * pe[E_ACT_GAIN] * drive - pp[P_STIFF] * x1 - pp[P_DAMP] * v1
    f += pp[P_FORCE]
    if pe[E_LUGRE] > 0.5:
        s0 = pe[E_S0]
        dz = v1 - s0 * abs(v1) * z / stribeck_level(v1, pp[P_FC], pp[P_FS], pp[P_VS], pp[P_DELTA])
        f -= s0 * z + pe[E_S1] * dz + pe[E_S2] * v1
    else:
        dz = 0.0
        f -= stribeck_force(
            v1, pp[P_FC], pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG]
        )
    n_poly = int(pe[E_POLY_N])
    if n_poly > 0:
        fx = 0.0
        for k in range(n_poly - 1, -1, -1):
            fx = fx * x1 + pe[E_POLY0 + k]
        f += fx
    if pe[E_TWO_MASS] > 0.5:
        f12 = pe[E_K12] * (x1 - x2) + pe[E_D12] * (v1 - v2)
        return v1, (f - f12) / pe[E_M1], dz, dcur, v2, f12 / pe[E_M2]
    return v1, f / pe[E_M1], dz, dcur, 0.0, 0.0


def rk4_hold_ext(s, u, pp, pe, dt, substeps):
    """One sample of the extended ZOH plant; returns the new 6-state list."""
    h = dt / substeps
    hh = 0.5 * h
    s = list(s)
    for _ in range(substeps):
        a = ext_rates(*s, u, pp, pe)
        b = ext_rates(*[s[i] + hh * a[i] for i in range(6)], u, pp, pe)
        c = ext_rates(*[s[i] + hh * b[i] for i in range(6)], u, pp, pe)
        d = ext_rates(*[s[i] + h * c[i] for i in range(6)], u, pp, pe)
        s = [s[i] + h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]) for i in range(6)]
    return s


def bristle_exponential(v, z, tau, sigma0, coulomb, static, v_s, delta):
    if v == 0.0:
        return z
    g = stribeck_level(v, coulomb, static, v_s, delta)
    z_ss = math.copysign(g, v) / sigma0
    return z - (z_ss - z) * math.expm1(-sigma0 * abs(v) * tau / g)


def strang_hold_ext(s, u, pp, pe, dt, substeps):
    """plant.lugre.integrator: exponential: exact z half steps around RK4 at a frozen z."""
    h = dt / substeps
    hh = 0.5 * h
    s0, fc, fs, vs, dl = pe[E_S0], pp[P_FC], pp[P_FS], pp[P_VS], pp[P_DELTA]
    s = list(s)
    for _ in range(substeps):
        s[2] = bristle_exponential(s[1], s[2], hh, s0, fc, fs, vs, dl)
        a = ext_rates(*s, u, pp, pe)
        b = ext_rates(*[s[i] + hh * a[i] if i != 2 else s[2] for i in range(6)], u, pp, pe)
        c = ext_rates(*[s[i] + hh * b[i] if i != 2 else s[2] for i in range(6)], u, pp, pe)
        d = ext_rates(*[s[i] + h * c[i] if i != 2 else s[2] for i in range(6)], u, pp, pe)
        s = [
            s[i] + h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]) if i != 2 else s[2]
            for i in range(6)
        ]
        s[2] = bristle_exponential(s[1], s[2], hh, s0, fc, fs, vs, dl)
    return s


def periodic_error(x, amplitude, period, phase):
    return amplitude * math.sin(2.0 * math.pi * x / period + phase)


def feature(code, y, v, xi, un, r, rd, rdd, vs, delta, katg, sign_mode):
    if code == F_X1:
        return y
    if code == F_X2:
        return v
    if code == F_ONE:
        return 1.0
    if code == F_BETA4:
        return (1.0 - stribeck_shape(v, vs, delta)) * sign_approx(v, sign_mode, katg)
    if code == F_BETA5:
        return stribeck_shape(v, vs, delta) * sign_approx(v, sign_mode, katg)
    if code == F_X1SQ:
        return y * y
    if code == F_X2SQ:
        return v * v
    if code == F_X1X2:
        return y * v
    if code == F_UN:
        return un
    if code == F_XI:
        return xi
    if code == F_R:
        return r
    if code == F_RD:
        return rd
    if code == F_RDD:
        return rdd
    return math.nan


def project(w, y, gamma, wmax, eps):
    """Lavretsky & Wise projection, as ``kernel._project``; returns the update direction."""
    n = len(w)
    ww = 0.0
    for i in range(n):
        ww += w[i] * w[i]
    f = ((1.0 + eps) * ww - wmax * wmax) / (eps * wmax * wmax)
    gy = 0.0
    gg = 0.0
    scale = 2.0 * (1.0 + eps) / (eps * wmax * wmax)
    for i in range(n):
        gi = scale * w[i]
        gy += gi * gamma[i] * y[i]
        gg += gi * gamma[i] * gi
    out = [gamma[i] * y[i] for i in range(n)]
    if f > 0.0 and gy > 0.0 and gg > 0.0:
        c = f * gy / gg
        for i in range(n):
            out[i] -= c * gamma[i] * scale * w[i]
    return out


def dob_at_rest(a, b, c, d, y0):
    """DOB states at rest on ``y = y0`` (``kernel._dob_at_rest``; numpy's solve, once)."""
    import numpy as np

    a, b = np.asarray(a, float), np.asarray(b, float)
    n = a.shape[0]
    gm = np.linalg.solve(np.eye(n) - a, b)
    gy = d[0][0]
    gu = d[0][1]
    for j in range(n):
        gy += c[0][j] * float(gm[j, 0])
        gu += c[0][j] * float(gm[j, 1])
    u0 = -gy * y0 / gu if gu != 0.0 else 0.0
    return [float(gm[j, 0]) * y0 + float(gm[j, 1]) * u0 for j in range(n)]


def apply_events(pp, pe, events, k):
    """``engine.scenario.apply_events``: the scheduled parameters at sample ``k``."""
    for vec, idx, k0, n_ramp, v0, v1 in events:
        if k < k0 or k > k0 + n_ramp:
            continue
        val = v1 if k - k0 >= n_ramp else v0 + (v1 - v0) * ((k - k0) / n_ramp)
        if vec == 0:
            pp[idx] = val
        else:
            pe[idx] = val
