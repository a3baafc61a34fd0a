"""The compiled sampled-data loop: plant, sensor, estimators, nominal, adaptive and DOB control.

One call of :func:`simulate` (one run at the controller's sample time ``Ts``) is the numpy
:func:`~npmdm_cli.engine.start.initial_state`, then :func:`advance`; a long run calls it per
chunk of samples with one :class:`~npmdm_cli.engine.inputs.State`, which carries what each
sample leaves to the next (the samples of one call, bit for bit, in constant memory).
Per sample ``k`` (time ``t_k = k Ts``) it

1. measures ``y_k = x1 + n_k`` (Gaussian noise drawn by the caller), optionally quantised;
2. estimates the velocity ``v_k`` with the discretised differentiator ``G_a`` (Eq. 4);
3. takes ``r, r_dot, r_ddot`` analytic, or from the same filter applied to ``r``;
4. forms ``x~ = [y, v, x_I]`` and the nominal control, Eq. (31) (or Eq. 12 without
   feed-forward);
5. runs the adaptive slot ``u_ad = W^T phi`` with ``s = (x~ - x_m)^T P B~`` (Eq. 50, 62, 102);
   with ``run.observer`` the observer ``x^`` of :mod:`npmdm_cli.control.observer` takes the
   place of ``x_m`` and of ``v`` (code 2, ``measured``) or of all of ``[y, v, x_I]`` (code 1,
   ``estimate``) in the nominal control and the features (output feedback, Ch. 6);
6. subtracts the DOB estimate (Eq. 32-34) and saturates: ``u = sat(u_n - u_ad - u_dob)``,
   counting the samples of the record's metrics window ``[win_k0, win_k1)`` where the
   limits clipped ``u`` (``out.n_sat``) and keeping the largest ``|W|^2`` that ``u_ad`` used
   (``out.w_sq_max``);
7. updates ``W`` by the integral-type laws, the filters, ``x_I += Ts e`` (forward Euler, as
   Simulink's discrete integrator; with ``run.anti_windup`` clamped or back-calculated from
   ``u`` and the unclipped ``u_c``, :mod:`npmdm_cli.control.anti_windup`) and the reference
   model ``x_m`` (exact ZOH discretisation of Eq. 41/66);
8. integrates the plant over ``[t_k, t_k + Ts]`` with ``u`` held (RK4 substeps): Eq. (1)-(3)
   (``plant.rk4_hold``), or, with ``run.plant_ext``, the plant with the machine extensions
   (``extended_plant.hold_ext``: LuGre, actuator lag, F_x(x), a second mass whose
   position the sensor then reads; RK4, or with ``plant.lugre.integrator: exponential`` a
   Strang splitting with an exact bristle update), plus an interferometer periodic error in step 1.

The inputs are the NamedTuples and the record of :mod:`npmdm_cli.engine.inputs`; no Python
object enters the loop. The laws' and features' steps are the ``@kernel_function``\\ s of
:mod:`npmdm_cli.control`, compiled here. Every dispatch on a code (law, feature, DOB kind,
sign mode) ends in ``STATUS_BAD_CODE``, never in a default branch.
"""

from __future__ import annotations

import math

import numba
from numba import njit

from npmdm_cli.util.jit import compile_kernel_functions, watch_compiles

compile_kernel_functions(
    njit(cache=True, error_model="numpy", inline="always")
)  # the features and friction inlined: no call per sample
watch_compiles()  # a cache miss says so once and stays out of the progress ETA

from npmdm_cli.control import anti_windup as AW  # noqa: E402  (after the kernels compile)
from npmdm_cli.control import dob as D  # noqa: E402
from npmdm_cli.control import features as F  # noqa: E402
from npmdm_cli.control import observer as O  # noqa: E402
from npmdm_cli.control.laws import (  # noqa: E402
    dead_zone,
    derivative_free,
    e_mod,
    integral,
    none,
    projection,
    sigma,
)
from npmdm_cli.engine.codes import (  # noqa: E402
    STATUS_BAD_CODE,
    STATUS_BAD_SHAPE,
    STATUS_BOUND,
    STATUS_NONFINITE,
    STATUS_OK,
)
from npmdm_cli.engine.plan import full_loop  # noqa: E402
from npmdm_cli.engine.scenario import apply_events  # noqa: E402
from npmdm_cli.engine.start import initial_state  # noqa: E402
from npmdm_cli.models.extended_plant import E_TWO_MASS, X_POS2, hold_ext  # noqa: E402
from npmdm_cli.models.friction import SIGN_ATAN, SIGN_EXACT  # noqa: E402
from npmdm_cli.models.plant import rk4_hold  # noqa: E402
from npmdm_cli.models.plant_setup import P_SIGN  # noqa: E402
from npmdm_cli.models.sensor import periodic_error  # noqa: E402

__all__ = ["advance", "compiled_loop", "load_kernel", "simulate"]


def simulate(inp, out, trace_every):
    """Simulate one run (:class:`~npmdm_cli.engine.inputs.Inputs`) into ``out``.

    Returns ``(status, samples_done, w_final)``. The error stored in ``out.e`` is
    ``r - x1`` with the true ``x1`` when ``run.e_true`` and with the measured ``y``
    otherwise (Eq. 35-36 are then computed by the caller over its window). Traces are kept
    every ``trace_every``-th sample (0: none) while ``out.trace`` has rows. :func:`advance`
    from :func:`initial_state` (numpy, once per run); the loop releases the GIL.
    """
    st = initial_state(inp)
    status, done = advance(inp, out, trace_every, st)
    return status, done, st.w


def advance(inp, out, trace_every, st):
    """Simulate the samples of ``inp.signals`` from the state ``st`` on; ``st`` is updated.

    ``inp.signals``, the scenario's ``hold`` and ``out.e`` hold this chunk's samples
    ``k0 .. k0 + m - 1`` with ``k0 = st.counts[0]`` (the samples done before); everything
    indexed by time (scenario events, delay lines, the derivative-free history, the traces)
    uses the run's sample number ``k``, so consecutive chunks give the samples of one call
    bit for bit. Returns ``(status, samples_done)``, the latter counted from the run's start.
    """
    return compiled_loop(inp, out, trace_every, st, *_specialisation(inp, st))


def _specialisation(inp, st):
    """:func:`compiled_loop`'s last two arguments: ``ext_pe`` and ``full_ws``."""
    run, sc = inp.run, inp.scenario
    full = full_loop(run["law"], sc.idx.shape[0] > 0 or sc.hold.shape[0] > 0)
    return st.pe if run["plant_ext"] else None, st.scratch if full else None


def load_kernel(inp, out, trace_every) -> None:
    """Compile the :func:`compiled_loop` :func:`advance` calls for these arguments (or load it)."""
    st = initial_state(inp)
    args = (inp, out, trace_every, st, *_specialisation(inp, st))
    compiled_loop.compile(tuple(numba.typeof(a) for a in args))


@njit(cache=True, error_model="numpy", nogil=True, _nrt=False)
def compiled_loop(inp, out, trace_every, st, ext_pe, full_ws):
    """:func:`advance`'s loop. ``ext_pe`` (``st.pe`` for the extended plant, else None) picks
    the plant step by its type: numba prunes the other branch, so a run of Eq. (1)-(3) never
    compiles the extended plant (its runs get a specialisation of their own). ``full_ws``
    (``st.scratch`` for :func:`npmdm_cli.engine.plan.full_loop`'s runs, else None) does the
    same for the robust laws and the scenario's events and dropout (given None, a run that
    needs them ends in ``STATUS_BAD_CODE``). Without numba's reference counting
    (``_nrt=False``): the loop allocates nothing (its work arrays come with ``st``) and
    borrows every array from its caller, so numba emits no incref and decref per copy of an
    array or a tuple of them (a seventh of the compile).
    """
    # every field unpacked once: no copy of the whole tuple per access
    run, plant, sig, flt, nom, model, lw, obs, sc = inp
    (x, zv, zr, zd, xm, w, hist, ubuf, ybuf, pp, pe, scalars, counts, phi, scratch, zd_old) = st
    obs_ad, obs_br, obs_by = obs
    r, rd, rdd, noise = sig
    dv_a, dv_b, dv_c, dv_d = flt.dv
    dob_a, dob_b, dob_c, dob_d = flt.dob
    k_tilde, kf_tilde = nom
    am_d, bm_d, pb = model
    features, gain, omega, w0 = lw
    e_out, trace, w_trace, phi_trace, n_sat_out, w_sq_out = out
    k0 = counts[0]  # this chunk's first sample
    m = r.shape[0]
    n = k0 + m
    nf = features.shape[0]
    # the loop indexes without bounds checks: every per-sample array must be long enough
    if min(rd.shape[0], rdd.shape[0], noise.shape[0], e_out.shape[0]) < m:
        return STATUS_BAD_SHAPE, k0
    if min(gain.shape[0], omega.shape[0], w_trace.shape[1], phi_trace.shape[1], w.shape[0]) < nf:
        return STATUS_BAD_SHAPE, k0
    if min(hist.shape[1], phi.shape[0], scratch.shape[0]) < nf:
        return STATUS_BAD_SHAPE, k0
    if n_sat_out.shape[0] < 1 or w_sq_out.shape[0] < 1:
        return STATUS_BAD_SHAPE, k0
    # DOB kind (Eq. 32-34; SNR: the controller gets y_hat); unknown codes end the run here
    dob = run.dob
    if dob == D.DOB_NONE:
        use_dob = False
        filter_y = False
    elif dob == D.DOB_CLASSICAL:
        use_dob = True
        filter_y = False
    elif dob == D.DOB_SNR and dob_c.shape[0] > 1:
        use_dob = True
        filter_y = True
    else:
        return STATUS_BAD_CODE, k0
    for mode in (run.sign, int(plant.pp[P_SIGN])):  # the sign modes, the feature codes
        if mode != SIGN_EXACT and mode != SIGN_ATAN:
            return STATUS_BAD_CODE, k0
    if not F.known(features):
        return STATUS_BAD_CODE, k0
    aw = run.anti_windup  # anti-windup of x_I (0: none, the thesis)
    if aw != AW.NONE and aw != AW.CLAMP and aw != AW.BACK_CALCULATION:
        return STATUS_BAD_CODE, k0
    k_aw = AW.back_calculation_gain(run.aw_gain, run.ts, k_tilde[2])
    law = run.law
    # the observer-based reference model replaces Eq. (4) and x_m (Ch. 6)
    obs_full = run.observer == O.OBSERVER_RICCATI  # x^ for [x1, x2, x_I], else x^_2 only
    if run.observer == O.OBSERVER_NONE:
        use_obs = False
    elif (obs_full or run.observer == O.OBSERVER_VELOCITY) and obs_ad.shape[0] == 3:
        use_obs = True
    else:
        return STATUS_BAD_CODE, k0
    # plant state: [x1, x2] of Eq. (2a), or the extended [x1, v1, z, i, x2, v2]; the sensor
    # reads x[im] (im = 0, or the second mass's X_POS2) and x[im + 1] is its velocity
    ext = ext_pe is not None
    if run.plant_ext != ext:
        return STATUS_BAD_CODE, k0
    im = X_POS2 if ext and plant.pe[E_TWO_MASS] > 0.5 else 0
    pe_amp, pe_period, pe_phase = run.periodic_amp, run.periodic_period, run.periodic_phase
    nzd = dob_a.shape[0]
    if zd.shape[0] < nzd or zd_old.shape[0] < nzd:
        return STATUS_BAD_SHAPE, k0
    xi = scalars[0]
    u_prev = scalars[1]
    ts = run.ts
    substeps = run.substeps
    kp = run.k_p
    use_ff = run.feedforward
    ff_filter = run.ff_filter
    q = run.quantisation
    xbound = run.x_bound
    vs = run.v_s
    delta = run.delta
    katg = run.k_atg
    fsign = run.sign
    e_true = run.e_true
    v_true = run.v_true
    lo, hi = plant.u_lim[0], plant.u_lim[1]
    win0, win1 = run.win_k0, run.win_k1
    n_sat = n_sat_out[0]
    w_sq = w_sq_out[0]
    # the scenario: scheduled plant changes, sensor dropout (engine.scenario)
    n_ev = sc.idx.shape[0]
    hold = sc.hold
    has_hold = hold.shape[0] > 0
    if has_hold and hold.shape[0] < m:
        return STATUS_BAD_SHAPE, k0
    y_last = scalars[2]
    n_delay = run.u_delay  # samples between the computed u and the actuator
    n_ydelay = run.y_delay  # samples between the stage position and its reading
    if ubuf.shape[0] < n_delay or ybuf.shape[0] < n_ydelay:
        return STATUS_BAD_SHAPE, k0
    if full_ws is None and (n_ev > 0 or has_hold):
        return STATUS_BAD_CODE, k0  # the run's events or dropout: the full loop
    status = STATUS_OK
    rec = counts[1]
    k = k0
    while k < n:
        kc = k - k0  # this chunk's index of sample k
        if full_ws is not None and n_ev > 0:  # scenario: the plant for [t_k, t_k + Ts]
            apply_events(pp, pe, sc, k)
        # 1. sensor
        if n_ydelay > 0:
            slot_y = k % n_ydelay
            xr = ybuf[slot_y]  # the position n_ydelay samples ago
            ybuf[slot_y] = x[im]
        else:
            xr = x[im]
        y = xr + noise[kc]
        if pe_amp > 0.0:
            y += periodic_error(xr, pe_amp, pe_period, pe_phase)
        if q > 0.0:
            y = q * math.floor(y / q + 0.5)
        if full_ws is not None and has_hold:  # dropout: the sensor repeats its last reading
            if hold[kc] != 0:
                y = y_last
            else:
                y_last = y
        ym = y  # the raw measurement (DOB input, measured error); y is what the controller gets
        if filter_y:
            y = 0.0
            for j in range(nzd):
                y += dob_c[1, j] * zd[j]
            y += dob_d[1, 0] * ym
            y += dob_d[1, 1] * u_prev
        # 2. velocity estimate (Eq. 4)
        if v_true:
            v = x[im + 1]  # ideal velocity sensor (not the thesis's machine)
        else:
            v = dv_c[0, 0] * zv[0] + dv_c[0, 1] * zv[1] + dv_d[0, 0] * y
        yc = y  # with the observer v = x^_2 (so v - x_m2 = 0 in s); with code 1 all of x^
        xic = xi
        if use_obs:
            v = xm[1]
            if obs_full:
                yc = xm[0]
                xic = xm[2]
        # 3. reference derivatives
        rk = r[kc]
        if ff_filter:
            rdk = dv_c[0, 0] * zr[0] + dv_c[0, 1] * zr[1] + dv_d[0, 0] * rk
            rddk = dv_c[1, 0] * zr[0] + dv_c[1, 1] * zr[1] + dv_d[1, 0] * rk
        else:
            rdk = rd[kc]
            rddk = rdd[kc]
        # 4. nominal control, Eq. (31) or Eq. (12)
        e_k = rk - y
        un = -(k_tilde[0] * yc + k_tilde[1] * v + k_tilde[2] * xic)
        if use_ff:
            un += kf_tilde[0] * rk + kf_tilde[1] * rdk + kf_tilde[2] * rddk
        else:
            un += kp * rk
        # 5. adaptive control u_ad = W^T phi, s = e^T P B~; the derivative-free law (Eq. 102)
        #    updates W before u_ad is formed
        uad = 0.0
        s = 0.0
        if law != none.CODE:
            s = (y - xm[0]) * pb[0] + (v - xm[1]) * pb[1] + (xi - xm[2]) * pb[2]
            for i in range(nf):
                phi[i] = F.value(features[i], yc, v, xic, un, rk, rdk, rddk, vs, delta, katg, fsign)
            if law == derivative_free.CODE:
                derivative_free.step(w, phi, s, gain, omega, hist, k)
            wsq = 0.0
            for i in range(nf):
                uad += w[i] * phi[i]
                wsq += w[i] * w[i]
            if wsq > w_sq:
                w_sq = wsq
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
        u_c = (un - uad - udob) / (1.0 + d_u)
        u = u_c
        if u < lo:
            u = lo
            if win0 <= k < win1:
                n_sat += 1
        elif u > hi:
            u = hi
            if win0 <= k < win1:
                n_sat += 1
        udob += d_u * u
        # outputs at t_k
        e_out[kc] = rk - (x[im] if e_true else ym)
        if trace_every > 0 and k % trace_every == 0 and rec < trace.shape[0]:
            trace[rec, 0] = k * ts
            trace[rec, 1] = rk
            trace[rec, 2] = ym
            trace[rec, 3] = x[im]
            trace[rec, 4] = x[im + 1]
            trace[rec, 5] = v
            trace[rec, 6] = u
            trace[rec, 7] = un
            trace[rec, 8] = uad
            trace[rec, 9] = udob
            trace[rec, 10] = e_out[kc]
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
        # 7a. integral-type laws (Eq. 62, 86 and the robust variants), one branch per law
        if law == integral.CODE:
            integral.step(w, phi, s, gain, ts)
        elif full_ws is not None:  # the robust laws: compiled only for the full loop
            if law == sigma.CODE:
                sigma.step(w, phi, s, gain, ts, run.sigma)
            elif law == e_mod.CODE:
                e_mod.step(w, phi, s, gain, ts, run.mu)
            elif law == projection.CODE:
                projection.step(w, phi, s, gain, ts, run.w_max, run.epsilon, full_ws)
            elif law == dead_zone.CODE:
                dead_zone.step(w, phi, s, gain, ts, run.e0)
            elif law != none.CODE and law != derivative_free.CODE:
                status = STATUS_BAD_CODE  # a law without a kernel branch
                break
        elif law != none.CODE and law != derivative_free.CODE:
            status = STATUS_BAD_CODE  # a law without a kernel branch, or a robust law's run
            break  # without its specialisation
        # 7b. controller states: differentiators, DOB, reference model, x_I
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
        if use_obs:  # x^+ = Ad x^ + Br [r, rd, rdd] + By [y, x_I]
            m0 = xm[0]
            m1 = xm[1]
            m2 = xm[2]
            for i in range(3):
                xm[i] = (
                    obs_ad[i, 0] * m0
                    + obs_ad[i, 1] * m1
                    + obs_ad[i, 2] * m2
                    + obs_br[i, 0] * rk
                    + obs_br[i, 1] * rdk
                    + obs_br[i, 2] * rddk
                    + obs_by[i, 0] * y
                    + obs_by[i, 1] * xi
                )
        elif law != none.CODE:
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
        xi = AW.integrate(xi, e_k, ts, u, u_c, aw, k_tilde[2], k_aw)
        u_prev = u
        # 8. plant (with the actuator delay), and the divergence checks
        if n_delay > 0:
            slot_u = k % n_delay
            u_act = ubuf[slot_u]  # computed n_delay samples ago
            ubuf[slot_u] = u
        else:
            u_act = u
        if ext_pe is None:
            rk4_hold(x, u_act, pp, ts, substeps)
        else:
            hold_ext(x, u_act, pp, ext_pe, ts, substeps)
        if not (math.isfinite(x[0]) and math.isfinite(x[1]) and math.isfinite(x[im])):
            status = STATUS_NONFINITE
            k += 1
            break
        if abs(x[im]) > xbound:
            status = STATUS_BOUND
            k += 1
            break
        k += 1
    scalars[0] = xi
    scalars[1] = u_prev
    scalars[2] = y_last
    counts[0] = k
    counts[1] = rec
    n_sat_out[0] = n_sat
    w_sq_out[0] = w_sq
    return status, k
