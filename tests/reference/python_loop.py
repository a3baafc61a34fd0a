"""A straightforward pure-Python twin of :func:`npmdm_cli.engine.loop.simulate` (baseline only).

Same per-sample steps, same RK4 plant, same features and laws, same arithmetic in the same
order, so that it agrees with the compiled kernel bit for bit
(``tests/benchmarks/test_bench.py`` runs every registered law, feature, DOB kind and
observer mode through both). It is the tests' cross-check of the kernel and the baseline
of ``npmdm bench --full`` ("what would the loop cost without numba").

Written as one would write it without a compiler in mind, but not gratuitously slow: the
numpy inputs are turned into Python floats and lists once, the loop works on locals, the
plant and the friction are small functions as in ``plant.py`` and ``friction.py``.

Not part of the package: the tests and ``benchmarks/speed.py`` load this file from the
checkout.
"""

from __future__ import annotations

import math
from typing import NamedTuple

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
OBSERVER_NONE, OBSERVER_RICCATI, OBSERVER_VELOCITY = range(3)  # -- observer (control.observer)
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


# ---- machine extensions (npmdm_cli.models.extended_plant, lugre, actuator, position_force,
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


def _mat(a):
    return [[float(v) for v in row] for row in a]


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
    """``engine.scenario.apply_events``: the scheduled parameters at sample ``k`` (issue 12)."""
    for vec, idx, k0, n_ramp, v0, v1 in events:
        if k < k0 or k > k0 + n_ramp:
            continue
        val = v1 if k - k0 >= n_ramp else v0 + (v1 - v0) * ((k - k0) / n_ramp)
        if vec == 0:
            pp[idx] = val
        else:
            pe[idx] = val


class Result(NamedTuple):
    """What :func:`simulate` returns (the first five unpack as ``status, done, w, e, trace``)."""

    status: int
    samples_done: int
    w_final: list
    e: list  # the errors (NaN after a divergence)
    trace: list  # rows (TRACE_COLUMNS..., W..., phi...) every trace_every samples
    n_sat: int = 0  # samples of the window [win_k0, win_k1) with u clipped
    w_sq_max: float = 0.0  # the largest |W|^2 that u_ad used


def simulate(inputs, trace_every=0):
    """Same inputs as ``engine.loop.simulate`` (an ``engine.inputs.Inputs``) minus the outputs.

    Returns a :class:`Result`; ``trace`` is empty for ``trace_every = 0``.
    """
    run = inputs.run
    pp = [float(v) for v in inputs.plant.pp]
    x0, u_lim = inputs.plant.x0, inputs.plant.u_lim
    r, rd, rdd, noise = ([float(v) for v in a] for a in inputs.signals)
    k_tilde, kf_tilde = ([float(v) for v in a] for a in inputs.nominal)
    dv_a, dv_b, dv_c, dv_d = (_mat(a) for a in inputs.filters.dv)
    dob_a, dob_b, dob_c, dob_d = (_mat(a) for a in inputs.filters.dob)
    am_d, bm_d = _mat(inputs.model.am_d), _mat(inputs.model.bm_d)
    pb = [float(v) for v in inputs.model.pb]
    obs_ad, obs_br, obs_by = (_mat(a) for a in inputs.observer)  # -- observer
    features = [int(v) for v in inputs.law.features]
    gain, omega, w0 = ([float(v) for v in a] for a in inputs.law[1:])
    law = int(run["law"])
    substeps = int(run["substeps"])
    ts = float(run["ts"])
    dob = int(run["dob"])
    if dob not in (DOB_NONE, DOB_CLASSICAL, DOB_SNR):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    obs_full = int(run["observer"]) == OBSERVER_RICCATI  # -- observer
    use_obs = obs_full or int(run["observer"]) == OBSERVER_VELOCITY
    if int(run["observer"]) not in (OBSERVER_NONE, OBSERVER_RICCATI, OBSERVER_VELOCITY):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    aw = int(run["anti_windup"])  # -- anti-windup of x_I
    if aw not in (AW_NONE, AW_CLAMP, AW_BACK_CALCULATION):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    k_i = k_tilde[2]
    k_aw = 0.0 if k_i == 0.0 else -float(run["aw_gain"]) / (ts * k_i)
    if any(
        math.isnan(feature(c, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0))
        for c in features
    ):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    n = len(r)
    nf = len(features)
    x1, x2 = float(x0[0]), float(x0[1])  # the measured body's position and velocity
    ext = bool(run["plant_ext"])
    pe = [float(v) for v in inputs.plant.pe]
    xs = [x1, x2, 0.0, 0.0, x1, x2]  # the extended plant's state (models.extended_plant)
    im = X_POS2 if ext and pe[E_TWO_MASS] > 0.5 else 0
    pe_amp = float(run["periodic_amp"])
    pe_period = float(run["periodic_period"])
    pe_phase = float(run["periodic_phase"])
    zv = [x1, 0.0]
    zr = [r[0], 0.0]
    nzd = len(dob_a)
    zd = [0.0] * nzd
    xm = [x1, 0.0, 0.0]
    xi = 0.0
    u_prev = 0.0
    kp = float(run["k_p"])
    use_ff = bool(run["feedforward"])
    ff_filter = bool(run["ff_filter"])
    use_dob = dob != DOB_NONE
    filter_y = dob == DOB_SNR
    if use_dob and x1 != 0.0:
        zd = dob_at_rest(dob_a, dob_b, dob_c, dob_d, x1)
    q = float(run["quantisation"])
    xbound = float(run["x_bound"])
    vs = float(run["v_s"])
    delta = float(run["delta"])
    katg = float(run["k_atg"])
    fsign = int(run["sign"])
    e_true = bool(run["e_true"])
    v_true = bool(run["v_true"])
    lo, hi = float(u_lim[0]), float(u_lim[1])
    win0, win1 = int(run["win_k0"]), int(run["win_k1"])
    n_sat = 0
    w_sq = 0.0
    n_delay = int(run["u_delay"])
    ubuf = [0.0] * max(n_delay, 1)
    n_ydelay = int(run["y_delay"])
    ybuf = [x1] * max(n_ydelay, 1)
    w = [float(v) for v in w0]
    phi = [0.0] * nf
    # scenario (issue 12): scheduled plant changes and the sensor's dropout mask
    sc = inputs.scenario
    events = [
        (int(a), int(b), int(c), int(d), float(e), float(f))
        for a, b, c, d, e, f in zip(sc.vec, sc.idx, sc.k0, sc.n_ramp, sc.v0, sc.v1, strict=True)
    ]
    hold = [int(v) for v in sc.hold]
    y_last = float(x0[0])
    nbuf = max(int(run["delay_samples"]), 1)
    hist = [list(w) for _ in range(nbuf)]
    e_out = [math.nan] * n
    trace = []
    status = STATUS_OK
    k = 0
    while k < n:
        if events:
            apply_events(pp, pe, events, k)
        # 1. sensor
        if n_ydelay > 0:
            slot_y = k % n_ydelay
            xr = ybuf[slot_y]
            ybuf[slot_y] = x1
        else:
            xr = x1
        y = xr + noise[k]
        if pe_amp > 0.0:
            y += periodic_error(xr, pe_amp, pe_period, pe_phase)
        if q > 0.0:
            y = q * math.floor(y / q + 0.5)
        if hold:  # scenario dropout: the sensor repeats its last reading
            if hold[k] != 0:
                y = y_last
            else:
                y_last = y
        ym = y  # raw measurement; y is what the controller gets
        if filter_y:
            y = 0.0
            c1 = dob_c[1]
            for j in range(nzd):
                y += c1[j] * zd[j]
            y += dob_d[1][0] * ym
            y += dob_d[1][1] * u_prev
        # 2. velocity estimate
        if v_true:
            v = x2
        else:
            v = dv_c[0][0] * zv[0] + dv_c[0][1] * zv[1] + dv_d[0][0] * y
        yc, xic = y, xi  # -- observer: x^ for the controller's [x1, x2, x_I]
        if use_obs:
            v = xm[1]
            if obs_full:
                yc, xic = xm[0], xm[2]
        # 3. reference derivatives
        rk = r[k]
        if ff_filter:
            rdk = dv_c[0][0] * zr[0] + dv_c[0][1] * zr[1] + dv_d[0][0] * rk
            rddk = dv_c[1][0] * zr[0] + dv_c[1][1] * zr[1] + dv_d[1][0] * rk
        else:
            rdk = rd[k]
            rddk = rdd[k]
        # 4. nominal control
        e_k = rk - y
        un = -(k_tilde[0] * yc + k_tilde[1] * v + k_tilde[2] * xic)
        if use_ff:
            un += kf_tilde[0] * rk + kf_tilde[1] * rdk + kf_tilde[2] * rddk
        else:
            un += kp * rk
        # 5. adaptive control
        uad = 0.0
        s = 0.0
        if law != LAW_NONE:
            s = (y - xm[0]) * pb[0] + (v - xm[1]) * pb[1] + (xi - xm[2]) * pb[2]
            for i in range(nf):
                phi[i] = feature(features[i], yc, v, xic, un, rk, rdk, rddk, vs, delta, katg, fsign)
            if law == LAW_DERIVATIVE_FREE:
                slot = k % nbuf
                row = hist[slot]
                for i in range(nf):
                    w[i] = omega[i] * row[i] + gain[i] * phi[i] * s
                    row[i] = w[i]
            for i in range(nf):
                uad += w[i] * phi[i]
            wsq = 0.0
            for i in range(nf):
                wsq += w[i] * w[i]
            w_sq = max(w_sq, wsq)
        # 6. DOB and saturation
        udob = 0.0
        d_u = 0.0
        if use_dob:
            c0 = dob_c[0]
            for j in range(nzd):
                udob += c0[j] * zd[j]
            udob += dob_d[0][0] * ym
            d_u = dob_d[0][1]
        u_c = (un - uad - udob) / (1.0 + d_u)
        u = u_c
        clipped = u < lo or u > hi
        if u < lo:
            u = lo
        elif u > hi:
            u = hi
        if clipped and win0 <= k < win1:
            n_sat += 1
        udob += d_u * u
        e_out[k] = rk - (x1 if e_true else ym)
        if trace_every > 0 and k % trace_every == 0:
            trace.append(
                (k * ts, rk, ym, x1, x2, v, u, un, uad, udob, e_out[k])
                + (xm[0], xm[1], xm[2], xi, s, rdk, rddk)
                + tuple(w)
                + tuple(phi)
            )
        # 7. integral laws
        if law == LAW_INTEGRAL:
            for i in range(nf):
                w[i] += ts * gain[i] * phi[i] * s
        elif law == LAW_SIGMA or law == LAW_E_MOD:
            leak = float(run["sigma"]) if law == LAW_SIGMA else float(run["mu"]) * abs(s)
            for i in range(nf):
                w[i] = (w[i] + ts * gain[i] * phi[i] * s) / (1.0 + ts * gain[i] * leak)
        elif law == LAW_PROJECTION:
            for i in range(nf):
                phi[i] = phi[i] * s
            step = project(w, phi, gain, float(run["w_max"]), float(run["epsilon"]))
            for i in range(nf):
                w[i] += ts * step[i]
        elif law == LAW_DEAD_ZONE:
            if abs(s) > float(run["e0"]):
                for i in range(nf):
                    w[i] += ts * gain[i] * phi[i] * s
        elif law not in (LAW_NONE, LAW_DERIVATIVE_FREE):
            status = STATUS_BAD_CODE
            break
        # controller states
        z0, z1 = zv
        zv[0] = dv_a[0][0] * z0 + dv_a[0][1] * z1 + dv_b[0][0] * y
        zv[1] = dv_a[1][0] * z0 + dv_a[1][1] * z1 + dv_b[1][0] * y
        if ff_filter:
            z0, z1 = zr
            zr[0] = dv_a[0][0] * z0 + dv_a[0][1] * z1 + dv_b[0][0] * rk
            zr[1] = dv_a[1][0] * z0 + dv_a[1][1] * z1 + dv_b[1][0] * rk
        if use_dob:
            zd_old = list(zd)
            for i in range(nzd):
                a = dob_a[i]
                acc = 0.0
                for j in range(nzd):
                    acc += a[j] * zd_old[j]
                acc += dob_b[i][0] * ym
                acc += dob_b[i][1] * u
                zd[i] = acc
        if use_obs:  # -- observer
            m0, m1, m2 = xm
            for i in range(3):
                a, b, c = obs_ad[i], obs_br[i], obs_by[i]
                xm[i] = (
                    a[0] * m0 + a[1] * m1 + a[2] * m2 + b[0] * rk + b[1] * rdk + b[2] * rddk
                    + c[0] * y + c[1] * xi
                )  # fmt: skip
        elif law != LAW_NONE:
            m0, m1, m2 = xm
            for i in range(3):
                a = am_d[i]
                b = bm_d[i]
                xm[i] = a[0] * m0 + a[1] * m1 + a[2] * m2 + b[0] * rk + b[1] * rdk + b[2] * rddk
        if aw == AW_BACK_CALCULATION:
            xi += ts * (e_k + k_aw * (u - u_c))
        elif not (aw == AW_CLAMP and u != u_c and (u_c - u) * k_i * e_k < 0.0):
            xi += ts * e_k
        u_prev = u
        # 8. plant
        if n_delay > 0:
            slot_u = k % n_delay
            u_act = ubuf[slot_u]
            ubuf[slot_u] = u
        else:
            u_act = u
        if ext:
            if pe[E_LUGRE] > 1.5:  # plant.lugre.integrator: exponential
                xs = strang_hold_ext(xs, u_act, pp, pe, ts, substeps)
            else:
                xs = rk4_hold_ext(xs, u_act, pp, pe, ts, substeps)
            x1, x2 = xs[im], xs[im + 1]
            finite = math.isfinite(xs[0]) and math.isfinite(xs[1]) and math.isfinite(x1)
        else:
            x1, x2 = rk4_hold(x1, x2, u_act, pp, ts, substeps)
            finite = math.isfinite(x1) and math.isfinite(x2)
        if not finite:
            status = STATUS_NONFINITE
            k += 1
            break
        if abs(x1) > xbound:
            status = STATUS_BOUND
            k += 1
            break
        k += 1
    return Result(status, k, w, e_out, trace, n_sat, w_sq)


def run(inputs, trace_every=0):
    """``simulation.run``'s counterpart: call with a ``simulation.KernelInputs``."""
    return simulate(inputs.kernel, trace_every=trace_every)
