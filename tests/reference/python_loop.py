"""A straightforward pure-Python twin of :func:`npmdm_cli.engine.loop.simulate` (baseline only).

Same per-sample steps, same RK4 plant, same features and laws, same arithmetic in the same
order, so that it agrees with the compiled kernel bit for bit
(``tests/benchmarks/test_bench.py`` runs every registered law, feature, DOB kind and
observer mode through both). It is the tests' cross-check of the kernel and the baseline
of ``npmdm bench --full`` ("what would the loop cost without numba").

Written as one would write it without a compiler in mind, but not gratuitously slow: the
numpy inputs are turned into Python floats and lists once, the loop works on locals, the
plant and the friction are small functions as in ``plant.py`` and ``friction.py``.

The per-sample pieces it calls (plant, machine extensions, features, projection, DOB at
rest, scenario events) and the registries' codes are in ``python_parts.py`` beside it.

Not part of the package: the tests and ``benchmarks/speed.py`` load this file from the
checkout (and it loads ``python_parts.py``).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from typing import NamedTuple


def _load_parts() -> None:
    """Load ``python_parts.py`` from beside this file as ``npmdm_reference_python_parts``
    (once), so that the import below finds it without a package."""
    name = "npmdm_reference_python_parts"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            name, Path(__file__).with_name("python_parts.py")
        )
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)


_load_parts()
from npmdm_reference_python_parts import (  # noqa: E402
    AW_BACK_CALCULATION,
    AW_CLAMP,
    AW_NONE,
    DOB_CLASSICAL,
    DOB_NONE,
    DOB_SNR,
    E_LUGRE,
    E_TWO_MASS,
    LAW_DEAD_ZONE,
    LAW_DERIVATIVE_FREE,
    LAW_E_MOD,
    LAW_INTEGRAL,
    LAW_NONE,
    LAW_PROJECTION,
    LAW_SIGMA,
    OBSERVER_NONE,
    OBSERVER_RICCATI,
    OBSERVER_VELOCITY,
    STATUS_BAD_CODE,
    STATUS_BOUND,
    STATUS_NONFINITE,
    STATUS_OK,
    X_POS2,
    apply_events,
    dob_at_rest,
    feature,
    periodic_error,
    project,
    rk4_hold,
    rk4_hold_ext,
    strang_hold_ext,
)


def _mat(a):
    return [[float(v) for v in row] for row in a]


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
    obs_ad, obs_br, obs_by = (_mat(a) for a in inputs.observer)  # the observer
    features = [int(v) for v in inputs.law.features]
    gain, omega, w0 = ([float(v) for v in a] for a in inputs.law[1:])
    law = int(run["law"])
    substeps = int(run["substeps"])
    ts = float(run["ts"])
    dob = int(run["dob"])
    if dob not in (DOB_NONE, DOB_CLASSICAL, DOB_SNR):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    obs_full = int(run["observer"]) == OBSERVER_RICCATI  # the observer
    use_obs = obs_full or int(run["observer"]) == OBSERVER_VELOCITY
    if int(run["observer"]) not in (OBSERVER_NONE, OBSERVER_RICCATI, OBSERVER_VELOCITY):
        return Result(STATUS_BAD_CODE, 0, list(w0), [math.nan] * len(r), [])
    aw = int(run["anti_windup"])  # anti-windup of x_I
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
    # scenario: scheduled plant changes and the sensor's dropout mask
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
        yc, xic = y, xi  # the observer: x^ for the controller's [x1, x2, x_I]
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
        if use_obs:  # the observer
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
