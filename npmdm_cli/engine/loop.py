"""The compiled sampled-data loop: plant, sensor, estimators, nominal, adaptive and DOB control.

One call of :func:`simulate` runs one experiment at the controller's sample time ``Ts``.
Per sample ``k`` (time ``t_k = k Ts``) it

1. measures ``y_k = x1 + n_k`` (Gaussian noise drawn by the caller), optionally quantised;
2. estimates the velocity ``v_k`` with the discretised differentiator ``G_a`` (Eq. 4);
3. takes ``r, r_dot, r_ddot`` analytic, or from the same filter applied to ``r``;
4. forms ``x~ = [y, v, x_I]`` and the nominal control, Eq. (31) (or Eq. 12 without
   feed-forward);
5. runs the adaptive slot ``u_ad = W^T phi`` with ``s = (x~ - x_m)^T P B~`` (Eq. 50, 62, 102);
6. subtracts the DOB estimate (Eq. 32-34) and saturates: ``u = sat(u_n - u_ad - u_dob)``;
7. updates the filters, ``x_I += Ts e`` (forward Euler, as Simulink's discrete integrator)
   and the reference model ``x_m`` (exact ZOH discretisation of Eq. 41/66);
8. integrates the plant over ``[t_k, t_k + Ts]`` with ``u`` held (RK4 substeps).

Everything is plain floats and arrays; no Python object enters the loop. Traces are kept
only when the caller passes arrays with rows (``trace_every > 0``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from npmdm_cli.models.friction import sign_approx, stribeck_shape
from npmdm_cli.models.plant import rk4_hold

# ----- feature codes (phi entries); see controllers.FEATURES for names ----------------------
F_X1, F_X2, F_ONE, F_BETA4, F_BETA5, F_X1SQ, F_X2SQ, F_X1X2, F_UN, F_XI, F_R, F_RD, F_RDD = range(
    13
)
# ----- adaptive law codes ------------------------------------------------------------------
LAW_NONE, LAW_INTEGRAL, LAW_DERIVATIVE_FREE, LAW_SIGMA, LAW_E_MOD, LAW_PROJECTION = range(6)
# ----- run status codes --------------------------------------------------------------------
STATUS_OK, STATUS_NONFINITE, STATUS_BOUND = 0, 1, 2
# ----- trace columns -----------------------------------------------------------------------
TRACE_COLUMNS = (
    "t",
    "r",
    "y",
    "x1",
    "x2",
    "v_hat",
    "u",
    "u_n",
    "u_ad",
    "u_dob",
    "e",
    "x_m1",
    "x_m2",
    "x_m3",
    "x_i",
    "s",
    "r_dot",
    "r_ddot",
)
N_TRACE = len(TRACE_COLUMNS)

# Layout of the small float vector ``cp`` of controller scalars.
C_KP, C_FF, C_FF_FILTER, C_DOB, C_Q, C_XBOUND, C_VS, C_DELTA, C_KATG, C_SIGN = range(10)
C_LAW_SIGMA, C_LAW_MU, C_LAW_WMAX, C_LAW_EPS, C_E_TRUE, C_V_TRUE, C_UDELAY, C_YDELAY = range(10, 18)
N_CTRL_PARAMS = 18


@njit(cache=True, inline="always")
def _feature(code, y, v, xi, un, r, rd, rdd, vs, delta, katg, sign_mode):
    """One regressor entry ``phi_i`` (Eq. 39, 46-47, 77, 135, 184, 187)."""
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
    return rdd


@njit(cache=True)
def _project(w, y, gamma, wmax, eps, out):
    """Lavretsky & Wise projection ``Proj(W, Gamma y)`` with ``f = ((1+eps)|W|^2 - Wmax^2)/(eps Wmax^2)``.

    Writes the projected update direction (already multiplied by Gamma) into ``out``.
    """
    n = w.shape[0]
    ww = 0.0
    for i in range(n):
        ww += w[i] * w[i]
    f = ((1.0 + eps) * ww - wmax * wmax) / (eps * wmax * wmax)
    gy = 0.0  # grad_f^T Gamma y  (grad_f = 2 (1+eps) W / (eps Wmax^2))
    gg = 0.0  # grad_f^T Gamma grad_f
    scale = 2.0 * (1.0 + eps) / (eps * wmax * wmax)
    for i in range(n):
        gi = scale * w[i]
        gy += gi * gamma[i] * y[i]
        gg += gi * gamma[i] * gi
    for i in range(n):
        out[i] = gamma[i] * y[i]
    if f > 0.0 and gy > 0.0 and gg > 0.0:
        c = f * gy / gg
        for i in range(n):
            out[i] -= c * gamma[i] * scale * w[i]


@njit(cache=True)
def _dob_at_rest(a, b, c, d, y0, z):
    """Set the DOB states ``z`` to rest at ``y = y0`` and the ``u`` that zeroes ``u_dob``.

    ``z = (I - A)^-1 B [y0, u0]`` with ``u0`` from output 0's DC gains (``u0 = P_n(0)^-1 y0``
    for the SNR-DOB), so ``y_hat`` starts at ``y0`` rather than at 0.
    """
    n = a.shape[0]
    gm = np.linalg.solve(np.eye(n) - a, np.ascontiguousarray(b))
    gy = d[0, 0]
    gu = d[0, 1]
    for j in range(n):
        gy += c[0, j] * gm[j, 0]
        gu += c[0, j] * gm[j, 1]
    u0 = -gy * y0 / gu if gu != 0.0 else 0.0
    for j in range(n):
        z[j] = gm[j, 0] * y0 + gm[j, 1] * u0


@njit(cache=True)
def simulate(
    pp,  # plant parameters (plant.P_*)
    x0,  # initial plant state (2,)
    u_lim,  # (u_min, u_max)
    substeps,  # RK4 substeps per sample
    ts,  # sample time [s]
    r,
    rd,
    rdd,  # reference and its analytic derivatives (n,)
    noise,  # additive sensor noise per sample [m] (n,)
    cp,  # controller scalars (C_*)
    k_tilde,  # (3,) Eq. (17)
    kf_tilde,  # (3,) Eq. (31)
    dv_a,
    dv_b,
    dv_c,
    dv_d,  # differentiator for y: A (2,2), B (2,1), C (2,2), D (2,1)
    dob_a,
    dob_b,
    dob_c,
    dob_d,  # DOB: A (nz,nz), B (nz,2) inputs [y,u], C (no,nz), D (no,2); output 0 is u_dob,
    # output 1 (SNR-DOB, no = 2) the measurement y_hat the controller gets instead of y
    am_d,
    bm_d,  # reference model, discrete: x_m+ = Ad x_m + Bd [r, rd, rdd]
    pb,  # (3,) P B~
    features,  # int (nf,)
    law,  # int
    gain,  # (nf,) Gamma diagonal or K diagonal
    omega,  # (nf,) Omega_1 / Xi diagonal (derivative-free law)
    delay,  # int, tau in samples (derivative-free law)
    w0,  # (nf,) initial weights
    e_out,  # (n,) error output [m]
    trace_every,  # int, keep every k-th sample in the traces (0: none)
    trace,  # (n_rec, N_TRACE)
    w_trace,  # (n_rec, nf)
    phi_trace,  # (n_rec, nf)
):
    """Simulate one run; returns ``(status, samples_done, w_final)``.

    The error stored in ``e_out`` is ``r - x1`` with the true ``x1`` when
    ``cp[C_E_TRUE] == 1`` and with the measured ``y`` otherwise (Eq. 35-36 are then
    computed by the caller over its window).
    """
    n = r.shape[0]
    nf = features.shape[0]
    x = x0.copy()
    zv = np.zeros(2)
    zv[0] = x0[0]  # differentiator at rest on the initial position
    zr = np.zeros(2)
    zr[0] = r[0]
    nzd = dob_a.shape[0]
    zd = np.zeros(nzd)
    zd_old = np.zeros(nzd)
    xm = np.zeros(3)
    xm[0] = x0[0]
    xi = 0.0
    u_prev = 0.0
    kp = cp[C_KP]
    use_ff = cp[C_FF] > 0.5
    ff_filter = cp[C_FF_FILTER] > 0.5
    use_dob = cp[C_DOB] > 0.5  # 1: classical DOB, 2: SNR-DOB
    filter_y = use_dob and dob_c.shape[0] > 1
    if use_dob and x0[0] != 0.0:  # at rest on x0 (else a 2.7e5 * x0 kick on the first sample)
        _dob_at_rest(dob_a, dob_b, dob_c, dob_d, x0[0], zd)
    q = cp[C_Q]
    xbound = cp[C_XBOUND]
    vs = cp[C_VS]
    delta = cp[C_DELTA]
    katg = cp[C_KATG]
    fsign = int(cp[C_SIGN])
    e_true = cp[C_E_TRUE] > 0.5
    v_true = cp[C_V_TRUE] > 0.5
    lo = u_lim[0]
    n_delay = int(cp[C_UDELAY])  # samples between the computed u and the actuator
    ubuf = np.zeros(max(n_delay, 1))
    n_ydelay = int(cp[C_YDELAY])  # samples between the stage position and its reading
    ybuf = np.full(max(n_ydelay, 1), x0[0])
    hi = u_lim[1]
    w = w0.copy()
    phi = np.zeros(nf)
    step = np.zeros(nf)
    nbuf = max(delay, 1)
    hist = np.zeros((nbuf, nf))  # ring buffer of W(t - tau) for the derivative-free law
    for j in range(nbuf):
        hist[j] = w0
    status = STATUS_OK
    rec = 0
    k = 0
    while k < n:
        # 1. sensor
        if n_ydelay > 0:
            slot_y = k % n_ydelay
            y = ybuf[slot_y] + noise[k]  # the position n_ydelay samples ago
            ybuf[slot_y] = x[0]
        else:
            y = x[0] + noise[k]
        if q > 0.0:
            y = q * math.floor(y / q + 0.5)
        ym = y  # the raw measurement (DOB input, measured error); y is what the controller gets
        if filter_y:
            y = 0.0
            for j in range(nzd):
                y += dob_c[1, j] * zd[j]
            y += dob_d[1, 0] * ym
            y += dob_d[1, 1] * u_prev
        # 2. velocity estimate (Eq. 4)
        if v_true:
            v = x[1]  # ideal velocity sensor (not the thesis's machine)
        else:
            v = dv_c[0, 0] * zv[0] + dv_c[0, 1] * zv[1] + dv_d[0, 0] * y
        # 3. reference derivatives
        rk = r[k]
        if ff_filter:
            rdk = dv_c[0, 0] * zr[0] + dv_c[0, 1] * zr[1] + dv_d[0, 0] * rk
            rddk = dv_c[1, 0] * zr[0] + dv_c[1, 1] * zr[1] + dv_d[1, 0] * rk
        else:
            rdk = rd[k]
            rddk = rdd[k]
        # 4. nominal control, Eq. (31) or Eq. (12)
        e_k = rk - y
        un = -(k_tilde[0] * y + k_tilde[1] * v + k_tilde[2] * xi)
        if use_ff:
            un += kf_tilde[0] * rk + kf_tilde[1] * rdk + kf_tilde[2] * rddk
        else:
            un += kp * rk
        # 5. adaptive control u_ad = W^T phi, s = e^T P B~
        uad = 0.0
        s = 0.0
        if law != LAW_NONE:
            s = (y - xm[0]) * pb[0] + (v - xm[1]) * pb[1] + (xi - xm[2]) * pb[2]
            for i in range(nf):
                phi[i] = _feature(features[i], y, v, xi, un, rk, rdk, rddk, vs, delta, katg, fsign)
            if law == LAW_DERIVATIVE_FREE:
                # Eq. (102)-(104): W(t) = Omega1 W(t - tau) + K2 phi s
                slot = k % nbuf
                for i in range(nf):
                    w[i] = omega[i] * hist[slot, i] + gain[i] * phi[i] * s
                    hist[slot, i] = w[i]
            for i in range(nf):
                uad += w[i] * phi[i]
        # 6. DOB (Eq. 32-34) and saturation
        udob = 0.0
        d_u = 0.0
        if use_dob:
            for j in range(nzd):
                udob += dob_c[0, j] * zd[j]
            udob += dob_d[0, 0] * ym
            # the Tustin DOB feeds the current u through (D_u = -2.3e-3): solve the loop
            # u = u_n - u_ad - (udob + D_u u) exactly (1 + D_u > 0)
            d_u = dob_d[0, 1]
        u = (un - uad - udob) / (1.0 + d_u)
        if u < lo:
            u = lo
        elif u > hi:
            u = hi
        udob += d_u * u
        # outputs at t_k
        e_out[k] = rk - (x[0] if e_true else ym)
        if trace_every > 0 and k % trace_every == 0 and rec < trace.shape[0]:
            trace[rec, 0] = k * ts
            trace[rec, 1] = rk
            trace[rec, 2] = ym
            trace[rec, 3] = x[0]
            trace[rec, 4] = x[1]
            trace[rec, 5] = v
            trace[rec, 6] = u
            trace[rec, 7] = un
            trace[rec, 8] = uad
            trace[rec, 9] = udob
            trace[rec, 10] = e_out[k]
            trace[rec, 11] = xm[0]
            trace[rec, 12] = xm[1]
            trace[rec, 13] = xm[2]
            trace[rec, 14] = xi
            trace[rec, 15] = s
            trace[rec, 16] = rdk
            trace[rec, 17] = rddk
            for i in range(nf):
                w_trace[rec, i] = w[i]
                phi_trace[rec, i] = phi[i]
            rec += 1
        # 7. integral adaptive laws (Eq. 62, 86 and the robust baselines), forward Euler
        if law == LAW_INTEGRAL:
            for i in range(nf):
                w[i] += ts * gain[i] * phi[i] * s
        elif law == LAW_SIGMA or law == LAW_E_MOD:
            # leakage taken implicitly: W+ = (W + Ts G phi s) / (1 + Ts G leak), stable for
            # any Ts G leak (explicit Euler diverges once Ts G leak > 2)
            leak = cp[C_LAW_SIGMA] if law == LAW_SIGMA else cp[C_LAW_MU] * abs(s)
            for i in range(nf):
                w[i] = (w[i] + ts * gain[i] * phi[i] * s) / (1.0 + ts * gain[i] * leak)
        elif law == LAW_PROJECTION:
            for i in range(nf):
                phi[i] = phi[i] * s
            _project(w, phi, gain, cp[C_LAW_WMAX], cp[C_LAW_EPS], step)
            for i in range(nf):
                w[i] += ts * step[i]
        # controller states
        z0 = zv[0]
        z1 = zv[1]
        zv[0] = dv_a[0, 0] * z0 + dv_a[0, 1] * z1 + dv_b[0, 0] * y
        zv[1] = dv_a[1, 0] * z0 + dv_a[1, 1] * z1 + dv_b[1, 0] * y
        if ff_filter:
            z0 = zr[0]
            z1 = zr[1]
            zr[0] = dv_a[0, 0] * z0 + dv_a[0, 1] * z1 + dv_b[0, 0] * rk
            zr[1] = dv_a[1, 0] * z0 + dv_a[1, 1] * z1 + dv_b[1, 0] * rk
        if use_dob:
            for j in range(nzd):
                zd_old[j] = zd[j]
            for i in range(nzd):
                acc = 0.0
                for j in range(nzd):
                    acc += dob_a[i, j] * zd_old[j]
                acc += dob_b[i, 0] * ym
                acc += dob_b[i, 1] * u
                zd[i] = acc
        if law != LAW_NONE:
            m0 = xm[0]
            m1 = xm[1]
            m2 = xm[2]
            for i in range(3):
                xm[i] = (
                    am_d[i, 0] * m0
                    + am_d[i, 1] * m1
                    + am_d[i, 2] * m2
                    + bm_d[i, 0] * rk
                    + bm_d[i, 1] * rdk
                    + bm_d[i, 2] * rddk
                )
        xi += ts * e_k
        u_prev = u
        # 8. plant
        if n_delay > 0:
            slot_u = k % n_delay
            u_act = ubuf[slot_u]  # computed n_delay samples ago
            ubuf[slot_u] = u
        else:
            u_act = u
        rk4_hold(x, u_act, pp, ts, substeps)
        if not (math.isfinite(x[0]) and math.isfinite(x[1])):
            status = STATUS_NONFINITE
            k += 1
            break
        if abs(x[0]) > xbound:
            status = STATUS_BOUND
            k += 1
            break
        k += 1
    return status, k, w


@njit(cache=True, parallel=True)
def simulate_batch(
    pp,
    x0,
    u_lim,
    substeps,
    ts,
    r,
    rd,
    rdd,
    noise,
    n_steps,
    cp,
    k_tilde,
    kf_tilde,
    dv_a,
    dv_b,
    dv_c,
    dv_d,
    dob_a,
    dob_b,
    dob_c,
    dob_d,
    am_d,
    bm_d,
    pb,
    features,
    n_features,
    law,
    gain,
    omega,
    delay,
    w0,
    e_out,
    w_out,
):
    """Run many simulations in parallel threads (``prange`` over runs).

    Every argument of :func:`simulate` gets a leading run axis; signals are padded to the
    longest run (``n_steps[j]`` samples of run ``j`` are used) and regressors to the largest
    feature count (``n_features[j]``). No traces; the final weights go to ``w_out[j, :nf]``.
    Returns ``(status, samples_done)`` arrays.
    """
    nrun = r.shape[0]
    status = np.zeros(nrun, dtype=np.int64)
    done = np.zeros(nrun, dtype=np.int64)
    for j in prange(nrun):
        m = n_steps[j]
        nf = n_features[j]
        empty = np.zeros((0, N_TRACE))
        empty_w = np.zeros((0, nf))
        st, kk, wf = simulate(
            pp[j],
            x0[j],
            u_lim[j],
            substeps[j],
            ts[j],
            r[j, :m],
            rd[j, :m],
            rdd[j, :m],
            noise[j, :m],
            cp[j],
            k_tilde[j],
            kf_tilde[j],
            dv_a[j],
            dv_b[j],
            dv_c[j],
            dv_d[j],
            dob_a[j],
            dob_b[j],
            dob_c[j],
            dob_d[j],
            am_d[j],
            bm_d[j],
            pb[j],
            features[j, :nf],
            law[j],
            gain[j, :nf],
            omega[j, :nf],
            delay[j],
            w0[j, :nf],
            e_out[j, :m],
            0,
            empty,
            empty_w,
            empty_w,
        )
        status[j] = st
        done[j] = kk
        for i in range(nf):
            w_out[j, i] = wf[i]
    return status, done
