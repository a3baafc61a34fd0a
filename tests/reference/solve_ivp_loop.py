"""The closed loop in continuous time, integrated by ``scipy.integrate.solve_ivp`` (baseline only).

What a generic ODE-solver simulation of the same experiment costs. The controller is the
continuous-time original of the kernel's sampled one:

* plant Eq. (1)-(3) with the same parameters (states ``x1, x2``);
* the differentiator ``1/(tau s + 1)^2`` of Eq. (4) on ``y = x1 + n(t)`` (states ``z1, z2``,
  ``v = z2``);
* the integral state ``x_I' = r - y``;
* the classical DOB, Eq. (32)-(34), inputs ``[y, u]`` (states ``zd1, zd2``);
* PI-SFC with feed-forward, Eq. (31), ``u = sat(u_n - u_ad - u_dob)``;
* for the integral law and its robust variants (``ODE_LAWS`` of ``solve_ivp_laws.py``) the
  reference model ``x_m' = A_m x_m + B [r, r', r'']`` and ``W' = Gamma (phi s - leak)``
  as ODE states. With the controller's observer on (``control.observer``), the continuous
  observer ``x^' = A~ x^ + B~ u_n + R~ r + L_v ([y, x_I] - C x^)`` takes the reference
  model's states and ``v``'s place (``[y, v, x_I]``'s with ``feedback: estimate``, where it
  is the observer-based reference model ``A_m x^ + B_ref r_vec + ...``) in the control law
  and the features, and ``s = (y - x^_1) (P B~)_1 + (x_I - x^_3) (P B~)_3``. The
  derivative-free law ``W(t) = Omega W(t - tau) + K phi s`` is a delay (difference)
  equation, not an ODE: for those presets the continuous loop is PI-SFC only
  (``PI_SFC_LAWS``), and the result says so (``model``).

What it does not model it refuses with a :class:`ValueError` instead of running something
else: a law in neither table (a newly registered one until it gets its branch in
``solve_ivp_laws.py``, which holds the laws and the features), the
SNR DOB, the machine extensions of the plant, quantisation and sample delays, a reference
other than a sine.

The sensor noise is the same sample sequence as the kernel's, made a continuous signal by
linear interpolation between samples (``noise="linear"``, default; ``"zoh"`` holds it, which
puts a jump in the right-hand side every sample; ``"none"`` drops it).

The reference must be a sine (the benchmark's workload); derivatives are analytic.

Not part of the package: the tests and ``benchmarks/speed.py`` load this file from the
checkout (and it loads ``solve_ivp_laws.py`` from beside it).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from npmdm_cli.bench import load_module
from npmdm_cli.models.estimators import classical_dob_ss, differentiator_ss, tau_from_cutoff_hz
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

# loaded from beside this file (no package), then imported by the name it is registered as
load_module(Path(__file__).with_name("solve_ivp_laws.py"), "npmdm_reference_solve_ivp_laws")
from npmdm_reference_solve_ivp_laws import (  # noqa: E402
    ODE_LAWS,
    PI_SFC_LAWS,
    check_law,
    feature_vector,
    weight_rates,
)


@dataclass
class IvpResult:
    wall_s: float  # solve_ivp wall time
    samples: int  # controller-sample equivalents of simulated time (duration / Ts)
    n_steps: int  # accepted solver steps
    nfev: int  # right-hand-side evaluations
    model: str  # what the continuous loop contains
    e: np.ndarray  # r - y at the sample times (y with the same noise samples)
    success: bool
    message: str


def _plant_terms(pp):
    """``(m, c, d, k_m k_r, F_ext, F_c, F_s, sigma, v_s, delta, sign, k_atg)`` of ``pp``."""
    return (
        pp[P_MASS], pp[P_STIFF], pp[P_DAMP], pp[P_KM] * pp[P_KR], pp[P_FORCE], pp[P_FC],
        pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG],
    )  # fmt: skip


def _scenario_schedule(k_in, ts):
    """``pp(t)`` of the scenario's plant events in continuous time, or None.

    A step at ``t0 = k0 Ts``; a ramp linear in ``t`` from ``t0`` to ``t0 + n_ramp Ts`` (the
    kernel holds the ramp's value over each sample). Dropouts and ``pe`` events (the
    extended plant) have no continuous-time counterpart here: refused.
    """
    sc = getattr(k_in, "scenario", None)
    if sc is None or (sc.idx.shape[0] == 0 and sc.hold.shape[0] == 0):
        return None
    if sc.hold.shape[0] or any(int(v) != 0 for v in sc.vec):
        raise ValueError("solve_ivp baseline: plant-parameter events of Eq. (1)-(3) only")
    pp0 = [float(v) for v in k_in.plant.pp]
    events = [
        (int(i), int(k) * ts, int(nr) * ts, float(a), float(b))
        for i, k, nr, a, b in zip(sc.idx, sc.k0, sc.n_ramp, sc.v0, sc.v1, strict=True)
    ]

    def params_at(t: float) -> list[float]:
        p = list(pp0)
        for idx, t0, tr, v0, v1 in events:  # in time order: a later event takes over
            if t >= t0:
                p[idx] = v1 if t >= t0 + tr else v0 + (v1 - v0) * (t - t0) / tr
        return p

    return params_at


def build_rhs(cfg, inputs, noise: str = "linear"):
    """``(f(t, x), x0, model)`` of the continuous closed loop for ``inputs``."""
    ref = cfg.reference
    if ref.kind != "sine":
        raise ValueError("solve_ivp baseline: sine reference only")
    if cfg.estimator.derivatives != "analytic" or cfg.estimator.velocity != "differentiator":
        raise ValueError("solve_ivp baseline: analytic derivatives and the differentiator only")
    if not cfg.feedforward:
        raise ValueError("solve_ivp baseline: PI-SFC with feed-forward only")
    if cfg.dob.kind not in ("classical", "none"):
        raise ValueError("solve_ivp baseline: classical DOB or none")
    if cfg.sensor.quantisation_m > 0 or cfg.sensor.delay_samples or cfg.plant.input_delay_samples:
        raise ValueError("solve_ivp baseline: no quantisation and no sample delays")
    if cfg.plant.extended:
        raise ValueError("solve_ivp baseline: the plant of Eq. (1)-(3) only, no machine extension")
    k_in = inputs.kernel
    run = k_in.run
    if int(run["anti_windup"]):
        raise ValueError("solve_ivp baseline: the thesis's integrator only, no anti-windup")
    ts = float(run["ts"])
    amp, om, ph, off = (
        ref.amplitude_m,
        2.0 * math.pi * ref.frequency_hz,
        ref.phase_rad,
        ref.offset_m,
    )
    pp = [float(v) for v in k_in.plant.pp]
    m, c, d, g_u, f_ext, fc, fs, sig, vs_p, de_p, sgn_p, katg_p = _plant_terms(pp)
    params_at = _scenario_schedule(k_in, ts)  # None without plant events
    lo, hi = (float(v) for v in k_in.plant.u_lim)
    k0, k1, k2 = (float(v) for v in k_in.nominal.k_tilde)
    f0, f1, f2 = (float(v) for v in k_in.nominal.kf_tilde)
    da, db, _, _ = differentiator_ss(tau_from_cutoff_hz(cfg.estimator.cutoff_hz))
    a10, a11, b1 = float(da[1, 0]), float(da[1, 1]), float(db[1, 0])
    use_dob = cfg.dob.kind == "classical"
    oa, ob, oc, od = classical_dob_ss(inputs.nominal, cfg.dob.cutoff_rad_s)
    oa = [[float(v) for v in row] for row in oa]
    ob = [[float(v) for v in row] for row in ob]
    oc0, oc1, od0, od1 = float(oc[0, 0]), float(oc[0, 1]), float(od[0, 0]), float(od[0, 1])
    nv = [float(v) for v in k_in.signals.noise]
    nn = len(nv)
    law = int(run["law"])
    check_law(law)
    adaptive = law in ODE_LAWS
    obs_d = inputs.observer if int(run["observer"]) else None  # the observer
    if obs_d is not None:
        lv = [[float(x) for x in row] for row in obs_d.L_v]
        obs_full = int(run["observer"]) == 1  # control.observer.OBSERVER_RICCATI
        at = [[float(x) for x in row] for row in inputs.design.A_tilde]
        bt = [float(x) for x in inputs.design.B_tilde]
        rt = [float(x) for x in inputs.design.R_tilde]
    vs, de, katg, fsign = (
        float(run["v_s"]),
        float(run["delta"]),
        float(run["k_atg"]),
        int(run["sign"]),
    )
    feats = [int(v) for v in k_in.law.features]
    gain = [float(v) for v in k_in.law.gain]
    nf = len(feats)
    pb0, pb1, pb2 = (float(v) for v in k_in.model.pb)
    design = inputs.design
    b_in = design.B_mf.copy()
    b_in[:, 0] += design.R_tilde
    am = [[float(v) for v in row] for row in design.A_m]
    bm = [[float(v) for v in row] for row in b_in]
    sigma_leak = float(run["sigma"])
    mu = float(run["mu"])
    wmax, eps = float(run["w_max"]), float(run["epsilon"])
    e0 = float(run["e0"])
    mode = noise

    def noise_at(t: float) -> float:
        if mode == "none":
            return 0.0
        q = t / ts
        k = int(q)
        if k >= nn - 1:
            return nv[nn - 1]
        if mode == "zoh":
            return nv[k]
        return nv[k] + (q - k) * (nv[k + 1] - nv[k])

    def rhs(t, state):
        s_ = state.tolist()
        x1, x2, z1, z2, xi, q1, q2 = s_[:7]
        arg = om * t + ph
        sn, cs = math.sin(arg), math.cos(arg)
        r = off + amp * sn
        rd = amp * om * cs
        rdd = -amp * om * om * sn
        y = x1 + noise_at(t)
        v = z2
        yc, xic = y, xi
        out_obs = []
        if obs_d is not None:  # the observer: x^ for v (and [y, x_I] with feedback estimate)
            h1, h2, h3 = s_[7:10]
            v = h2
            if obs_full:
                yc, xic = h1, h3
        un = -(k0 * yc + k1 * v + k2 * xic) + (f0 * r + f1 * rd + f2 * rdd)
        if obs_d is not None:  # x^' = A~ x^ + B~ u_n + R~ r + L_v ([y, x_I] - C x^)
            iy, ii = y - h1, xi - h3
            out_obs = [
                at[i][0] * h1 + at[i][1] * h2 + at[i][2] * h3 + bt[i] * un + rt[i] * r
                + lv[i][0] * iy + lv[i][1] * ii
                for i in range(3)
            ]  # fmt: skip
        uad = 0.0
        out_ad = []
        if adaptive:
            m0, m1, m2 = s_[7:10]
            w = s_[10:]
            s = (y - m0) * pb0 + (v - m1) * pb1 + (xi - m2) * pb2
            phi = feature_vector(feats, yc, v, xic, un, r, rd, rdd, vs, de, katg, fsign)
            for i in range(nf):
                uad += w[i] * phi[i]
            dw = weight_rates(law, w, phi, s, gain, sigma_leak, mu, wmax, eps, e0)
            dm = [
                am[i][0] * m0
                + am[i][1] * m1
                + am[i][2] * m2
                + bm[i][0] * r
                + bm[i][1] * rd
                + bm[i][2] * rdd
                for i in range(3)
            ]
            out_ad = (dm if obs_d is None else []) + dw
        udob = oc0 * q1 + oc1 * q2 + od0 * y if use_dob else 0.0
        u = un - uad - udob
        u = lo if u < lo else (hi if u > hi else u)
        if use_dob:
            dq1 = oa[0][0] * q1 + oa[0][1] * q2 + ob[0][0] * y + ob[0][1] * u
            dq2 = oa[1][0] * q1 + oa[1][1] * q2 + ob[1][0] * y + ob[1][1] * u
        else:
            dq1 = dq2 = 0.0
        _ = od1  # D[0, 1] of the DOB is 0 (no algebraic loop through u)
        if params_at is None:
            fr = stribeck_force(x2, fc, fs, sig, vs_p, de_p, sgn_p, katg_p)
            acc = (g_u * u - c * x1 - d * x2 - fr + f_ext) / m
        else:  # the scheduled plant at time t (a continuous-time ramp)
            m_, c_, d_, g_, f_, fc_, fs_, sig_, vs_, de_, sg_, ka_ = _plant_terms(params_at(t))
            fr = stribeck_force(x2, fc_, fs_, sig_, vs_, de_, sg_, ka_)
            acc = (g_ * u - c_ * x1 - d_ * x2 - fr + f_) / m_
        dz2 = a10 * z1 + a11 * z2 + b1 * y
        return [x2, acc, z2, dz2, r - y, dq1, dq2, *out_obs, *out_ad]

    p0 = k_in.plant.x0
    x0 = [float(p0[0]), float(p0[1]), float(p0[0]), 0.0, 0.0, 0.0, 0.0]
    if adaptive or obs_d is not None:
        x0 += [float(p0[0]), 0.0, 0.0]  # x_m, or the observer's x^ (same start)
    if adaptive:
        x0 += [float(v) for v in k_in.law.w0]
        model = f"PI-SFC+FF+DOB, {ODE_LAWS[law]} law as ODE ({nf} weights)"
    else:
        model = "PI-SFC+FF+DOB only" + PI_SFC_LAWS[law]
    if obs_d is not None:
        model += ", Riccati observer for x_m and [y, v, x_I]"
    return rhs, np.array(x0), model


def pilot_atol(
    cfg,
    inputs,
    duration_s: float,
    rtol: float = 1e-8,
    max_step: float | None = None,
    noise: str = "linear",
    method: str = "RK45",
) -> np.ndarray:
    """``rtol`` times each state's largest magnitude in a loose (rtol 1e-5) pilot run."""
    ts = float(inputs.kernel.run["ts"])
    t_end = int(round(duration_s / ts)) * ts
    rhs, x0, _ = build_rhs(cfg, inputs, noise)
    max_step = ts if max_step is None else max_step
    pilot = solve_ivp(
        rhs, (0.0, t_end), x0, method=method, rtol=1e-5, atol=1e-30, max_step=max_step
    )
    scale = np.abs(pilot.y).max(axis=1)
    scale[scale == 0.0] = 1.0
    return rtol * scale


def simulate(
    cfg,
    inputs,
    duration_s: float,
    rtol: float = 1e-8,
    atol: np.ndarray | float | None = None,
    max_step: float | None = None,
    noise: str = "linear",
    method: str = "RK45",
) -> IvpResult:
    """Integrate the continuous loop over ``[0, duration_s]`` and time it.

    ``atol`` defaults to ``rtol`` times each state's largest magnitude in an untimed pilot
    run at ``rtol = 1e-5`` (the states span 1e-10 to 1e2 in their units, so a scalar atol
    is either meaningless or ruinous). ``max_step`` defaults to the sample time ``Ts``.
    """
    ts = float(inputs.kernel.run["ts"])
    n = int(round(duration_s / ts))
    t_end = n * ts
    rhs, x0, model = build_rhs(cfg, inputs, noise)
    max_step = ts if max_step is None else max_step
    if atol is None:
        atol = pilot_atol(cfg, inputs, duration_s, rtol, max_step, noise, method)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), x0, method=method, rtol=rtol, atol=atol, max_step=max_step)
    wall = time.perf_counter() - t0
    # error at the sample times (solver steps are much shorter than Ts: linear interpolation)
    t_k = np.arange(n) * ts
    ref = cfg.reference
    r = ref.offset_m + ref.amplitude_m * np.sin(2 * np.pi * ref.frequency_hz * t_k + ref.phase_rad)
    x1 = np.interp(t_k, sol.t, sol.y[0], right=np.nan)
    e = r - (x1 + (inputs.kernel.signals.noise[:n] if noise != "none" else 0.0))
    return IvpResult(
        wall_s=wall,
        samples=n,
        n_steps=len(sol.t) - 1,
        nfev=int(sol.nfev),
        model=model,
        e=e,
        success=bool(sol.success),
        message=str(sol.message),
    )
