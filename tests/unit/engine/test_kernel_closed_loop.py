"""The whole sampled-data loop of npmdm_cli.engine.loop (PI-SFC, no friction, no noise) against
independent solutions.

1. Discrete: the exact discretisation of the linear sampled-data closed loop, built here from
   the physical parameters (plant ZOH via expm over Ts, the differentiator of Eq. 4 in its own
   realisation and ZOH via expm, x_I by forward Euler, the control law of Eq. 12 or Eq. 31, and
   the DOB states when on) and iterated in numpy. Agreement: 1e-9 of max|x1| (measured 5e-15).
2. Continuous: the continuous closed loop (plant, velocity filter as ODE, integrator, u
   continuous) with scipy.integrate.solve_ivp. The sampled kernel at Ts = 1e-4 s differs from it
   by the sampling (ZOH of u, filters driven by held samples, Euler integrator): measured
   0.11-0.12 % of the reference amplitude without DOB, and the difference shrinks with Ts.

Plant = Table 1 with all friction zero, design = Table 1 (Table 11 weights), analytic reference
derivatives, sine 0.1 mm at 1 Hz for 1 s (|u| <= 0.07, far inside the saturation [-0.4, 0.75]).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.engine import codes as K
from npmdm_cli.models.parameters import TABLE1
from npmdm_cli.study import simulation as S

TS = 1e-4
AMP = 1e-4  # m
FREQ = 1.0  # Hz
DURATION = 1.0  # s
TAU_V = 1.0 / (2.0 * math.pi * 1000.0)  # velocity filter, cutoff 1 kHz (Section 1.4.3)
TAU_Q = 1.0 / 1000.0  # DOB Q-filter, w_c = 1000 rad/s (Eq. 33)

M, C, D = TABLE1.mass_kg, TABLE1.stiffness_N_per_m, TABLE1.damping_N_s_per_m
G = TABLE1.motor_constant_N_per_A * TABLE1.resistance_coefficient  # k_m k_r


def _cfg(ff, dob, ts=TS, **over):
    return ExperimentConfig(
        sample_time_s=ts,
        duration_s=DURATION,
        controllers=["pi_sfc"],
        feedforward=ff,
        reference={"kind": "sine", "amplitude_m": AMP, "frequency_hz": FREQ},
        plant={
            "parameters": "table1",
            "friction": {"coulomb_N": 0.0, "static_N": 0.0, "viscous_N_s_per_m": 0.0},
            **over.pop("plant", {}),
        },
        design={"parameters": "table1"},
        sensor={"noise_std_m": 0.0},
        estimator={"derivatives": "analytic", "discretisation": "zoh", "cutoff_hz": 1000.0},
        dob={"kind": "classical" if dob else "none", "cutoff_rad_s": 1000.0},
        **over,
    )


def _zoh(a, b, ts):
    n, m = a.shape[0], b.shape[1]
    blk = np.zeros((n + m, n + m))
    blk[:n, :n] = a
    blk[:n, n:] = b
    e = expm(blk * ts)
    return e[:n, :n], e[:n, n:]


def _ref_gain(design, ff):
    """Gain on [r, r_dot, r_ddot]: K~_f of Eq. (31) with feed-forward, [k_p, 0, 0] (Eq. 12) without."""
    return design.K_f_tilde.copy() if ff else np.array([design.k_p, 0.0, 0.0])


def _discrete_loop(ki, ff, dob):
    """Iterate the exact discrete-time closed loop; returns x1[k] and u[k] at t_k = k Ts.

    State X = [x1, x2, zv1, zv2, x_I, zd1, zd2, u_prev]. The plant and the velocity filter are
    discretised here from the physical parameters; the DOB uses the kernel's discrete matrices
    (their frequency responses are checked against Eq. 32-33 in test_estimators.py), with the
    current u on its direct u-feedthrough (the loop solved exactly, as the kernel does).
    """
    a_p = np.array([[0.0, 1.0], [-C / M, -D / M]])
    b_p = np.array([[0.0], [G / M]])
    phi, gam = _zoh(a_p, b_p, TS)
    a_v = np.array([[0.0, 1.0], [-1.0 / TAU_V**2, -2.0 / TAU_V]])  # 1/(tau s + 1)^2, z2 = z1'
    b_v = np.array([[0.0], [1.0 / TAU_V**2]])
    av_d, bv_d = _zoh(a_v, b_v, TS)
    ad, bd, cd, dd = ki.kernel.filters.dob
    kt = ki.design.k_tilde
    kr = _ref_gain(ki.design, ff)
    nx = 8
    ey = np.eye(nx)[0]  # y = x1 (no noise)
    ev = np.eye(nx)[3]  # v = z2 = G_a y (Eq. 4)
    exi = np.eye(nx)[4]
    ku = -(kt[0] * ey + kt[1] * ev + kt[2] * exi)  # u = ku X + kr [r, rd, rdd]
    if dob:
        # u = u_n - (C zd + D_y y + D_u u): the current u on the DOB's direct feedthrough,
        # solved exactly, as the kernel does
        e_dob = cd[0, 0] * np.eye(nx)[5] + cd[0, 1] * np.eye(nx)[6] + dd[0, 0] * ey
        ku = (ku - e_dob) / (1.0 + dd[0, 1])
        kr = kr / (1.0 + dd[0, 1])
    mx = np.zeros((nx, nx))
    nr = np.zeros((nx, 3))
    mx[:2, :2] = phi
    mx[:2] += np.outer(gam[:, 0], ku)
    nr[:2] += np.outer(gam[:, 0], kr)
    mx[2:4, 2:4] = av_d
    mx[2:4] += np.outer(bv_d[:, 0], ey)
    mx[4] = exi - TS * ey  # forward Euler: x_I += Ts (r - y)
    nr[4, 0] = TS
    if dob:
        mx[5:7, 5:7] = ad
        mx[5:7] += np.outer(bd[:, 0], ey) + np.outer(bd[:, 1], ku)
        nr[5:7] += np.outer(bd[:, 1], kr)
    mx[7] = ku
    nr[7] = kr
    refs = np.column_stack(ki.kernel.signals[:3])
    x = np.zeros(nx)
    n = refs.shape[0]
    x1 = np.empty(n)
    u = np.empty(n)
    for k in range(n):
        x1[k] = x[0]
        u[k] = ku @ x + kr @ refs[k]
        x = mx @ x + nr @ refs[k]
    return x1, u


def _run(ff, dob, ts=TS, trace_every=1, **over):
    cfg = _cfg(ff, dob, ts, **over)
    ki = S.prepare(cfg, cfg.controllers[0], noise_seed=0)
    return ki, S.run(ki, trace_every=trace_every)


CASES = [(False, False), (True, False), (False, True), (True, True)]
IDS = ["pi", "pi+ff", "pi+dob", "pi+ff+dob"]


@pytest.mark.parametrize(("ff", "dob"), CASES, ids=IDS)
def test_kernel_equals_exact_discrete_closed_loop(ff, dob):
    """x1 and u of the kernel equal the exact discrete loop: 1e-9 of max|x1| (measured 5e-15)
    and 1e-9 of max|u|; the saturation is never active."""
    ki, out = _run(ff, dob)
    assert out.status == K.STATUS_OK and out.samples_done == ki.n_steps
    assert ki.substeps == 1  # friction-free Table 1: the linear part needs one RK4 step
    x1, u = _discrete_loop(ki, ff, dob)
    tr = out.traces
    lo, hi = ki.kernel.plant.u_lim
    assert np.abs(tr["u"]).max() < 0.1 < min(-lo, hi)
    np.testing.assert_allclose(tr["x1"], x1, rtol=0, atol=1e-9 * np.abs(x1).max())
    np.testing.assert_allclose(tr["u"], u, rtol=0, atol=1e-9 * np.abs(u).max())
    # the error output is r - x1 (measured = true without noise)
    np.testing.assert_allclose(out.e, ki.kernel.signals.r - tr["x1"], rtol=0, atol=1e-18)
    assert np.abs(x1).max() == pytest.approx(AMP, rel=5e-3)  # it tracks the 0.1 mm sine


# ---- continuous closed loop ---------------------------------------------------------------------


def _continuous_matrices(design, ff):
    """X' = Mc X + Nc [r, rd, rdd], X = [x1, x2, z1, z2, x_I], u = -k~ [x1, z2, x_I] + kr Y."""
    kt = design.k_tilde
    kr = _ref_gain(design, ff)
    ku = np.array([-kt[0], 0.0, 0.0, -kt[1], -kt[2]])
    mc = np.zeros((5, 5))
    nc = np.zeros((5, 3))
    mc[0, 1] = 1.0
    mc[1, 0], mc[1, 1] = -C / M, -D / M
    mc[1] += G / M * ku
    nc[1] = G / M * kr
    mc[2, 3] = 1.0
    mc[3, 0], mc[3, 2], mc[3, 3] = 1.0 / TAU_V**2, -1.0 / TAU_V**2, -2.0 / TAU_V
    mc[4, 0] = -1.0
    nc[4, 0] = 1.0
    return mc, nc


def _reference(t):
    w = 2 * math.pi * FREQ
    return np.array([AMP * np.sin(w * t), AMP * w * np.cos(w * t), -AMP * w * w * np.sin(w * t)])


def _solve_continuous(design, ff, t_eval):
    mc, nc = _continuous_matrices(design, ff)
    sol = solve_ivp(
        lambda t, x: mc @ x + nc @ _reference(t),
        (0.0, t_eval[-1]),
        np.zeros(5),
        method="Radau",
        jac=mc,
        t_eval=t_eval,
        rtol=1e-10,
        atol=1e-15,
    )
    assert sol.success
    return sol.y[0]


def _exact_continuous(mc, nc, t):
    """Closed form for a sine input: particular (phasor) + homogeneous (expm) solution."""
    w = 2 * math.pi * FREQ
    phasor = np.array([-1j * AMP, AMP * w, 1j * AMP * w * w])  # Y(t) = Re(phasor e^{jwt})
    xp = np.linalg.solve(1j * w * np.eye(mc.shape[0]) - mc, nc @ phasor)
    step = expm(mc * (t[1] - t[0]))
    h = -np.real(xp)
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = h[0]
        h = step @ h
    return out + np.real(np.exp(1j * w * t) * xp[0])


@pytest.mark.parametrize("ff", [False, True], ids=["pi", "pi+ff"])
def test_kernel_against_continuous_loop(ff):
    """Kernel at Ts = 1e-4 s vs solve_ivp of the continuous loop: max|x1 diff| < 0.25 % of the
    amplitude (measured 0.107 % without, 0.116 % with feed-forward), and the difference is the
    sampling: at Ts/2 it is at least 1.5x smaller (measured 3.7x and 3.3x).

    solve_ivp itself is checked against the closed-form solution to 1e-9 of the amplitude.
    """
    ki, out = _run(ff, False)
    n2 = 2 * ki.n_steps
    t_fine = np.arange(n2) * (TS / 2)
    x_c = _solve_continuous(ki.design, ff, t_fine)
    mc, nc = _continuous_matrices(ki.design, ff)
    np.testing.assert_allclose(x_c, _exact_continuous(mc, nc, t_fine), rtol=0, atol=1e-9 * AMP)
    diff = np.abs(out.traces["x1"] - x_c[::2]).max() / AMP
    assert diff < 2.5e-3
    _, out2 = _run(ff, False, ts=TS / 2)
    diff2 = np.abs(out2.traces["x1"] - x_c).max() / AMP
    assert diff2 < diff / 1.5


@pytest.mark.parametrize("ff", [False, True], ids=["pi+dob", "pi+ff+dob"])
def test_kernel_with_dob_against_continuous_loop(ff):
    """With P = P_n and zero initial states the continuous DOB output is identically zero
    (d_hat = Q (P_n^-1 P_n u - u)), so the continuous DOB loop is the DOB-off loop: checked with
    the 9-state closed form to 1e-9 of the amplitude.

    The kernel differs from it by < 0.6 % of the amplitude (measured 0.30 %, 3x the DOB-off
    value): the ZOH-discretised DOB is not zero in the sampled loop; it outputs a spurious
    ~(m w_c^2/(k_m k_r)) (Ts/2) y_dot (see test_estimators.py::test_kernel_dob_y_path...),
    8.7e-3 here against |u| ~ 3e-3 at steady state. With a Tustin DOB this falls to 1e-6 and
    the difference to the DOB-off level (0.10 %).
    """
    ki, out = _run(ff, True)
    t = np.arange(ki.n_steps) * TS
    mc5, nc5 = _continuous_matrices(ki.design, ff)
    # 9 states: the 5 above plus w = Q y (w1, w2 = w1') and q = Q u (q1, q2 = q1')
    mc = np.zeros((9, 9))
    nc = np.zeros((9, 3))
    mc[:5, :5] = mc5
    nc[:5] = nc5
    w1dd = np.zeros(9)  # w1'' = (y - w1 - 2 tau w1') / tau^2
    w1dd[0], w1dd[5], w1dd[6] = 1.0 / TAU_Q**2, -1.0 / TAU_Q**2, -2.0 / TAU_Q
    d_hat = M / G * w1dd  # Q P_n^-1 y = (m w1'' + d w1' + c w1) / (k_m k_r), minus Q u = q1
    d_hat[6] += D / G
    d_hat[5] += C / G
    d_hat[7] -= 1.0
    mc[1] -= G / M * d_hat  # u = u_n - d_hat
    mc[5, 6] = 1.0
    mc[6] = w1dd
    mc[7, 8] = 1.0
    u_row = np.concatenate([mc5[1] * M / G, np.zeros(4)])  # u_n = (M/G) (x2' + c/m x1 + d/m x2)
    u_row[0] += C / G
    u_row[1] += D / G
    u_row = u_row - d_hat
    mc[8] = u_row / TAU_Q**2
    mc[8, 7] -= 1.0 / TAU_Q**2
    mc[8, 8] -= 2.0 / TAU_Q
    nc[8] = nc5[1] * M / G / TAU_Q**2
    x_dob = _exact_continuous(mc, nc, t)
    x_nodob = _exact_continuous(mc5, nc5, t)
    np.testing.assert_allclose(x_dob, x_nodob, rtol=0, atol=1e-9 * AMP)
    diff = np.abs(out.traces["x1"] - x_dob).max() / AMP
    assert diff < 6e-3


# ---- traces and divergence --------------------------------------------------------------------


def test_traces_only_when_asked():
    """trace_every=0: no traces at all; trace_every=7: every 7th sample, same values."""
    _, out0 = _run(True, False, trace_every=0)
    assert out0.traces == {}
    ki, out1 = _run(True, False, trace_every=1)
    _, out7 = _run(True, False, trace_every=7)
    n = ki.n_steps
    assert {*K.TRACE_COLUMNS, "W", "phi"} <= set(out1.traces)
    assert out1.traces["t"].shape == (n,)
    assert out7.traces["t"].shape == (math.ceil(n / 7),)
    np.testing.assert_allclose(out7.traces["t"], np.arange(0, n, 7) * TS, rtol=1e-15)
    for name in K.TRACE_COLUMNS:
        np.testing.assert_array_equal(out7.traces[name], out1.traces[name][::7])
    # the error signal does not depend on tracing
    np.testing.assert_array_equal(out0.e, out1.e)
    # the PI-SFC has no regressor: W and phi have zero columns
    assert out1.traces["W"].shape == (n, 0)


def test_tiny_position_bound_reports_bound_status():
    """plant.position_bound_m = 1e-9 m: |x1| passes it within the first samples -> STATUS_BOUND.

    The config validator refuses a reference beyond the bound, so the bound is set on the
    validated config (the kernel's own check is what is tested here).
    """
    cfg = _cfg(True, False)
    cfg = cfg.model_copy(update={"plant": cfg.plant.model_copy(update={"position_bound_m": 1e-9})})
    ki = S.prepare(cfg, cfg.controllers[0], noise_seed=0)
    out = S.run(ki, trace_every=1)
    assert out.status == K.STATUS_BOUND
    assert out.reason == K.STATUS_REASONS[K.STATUS_BOUND] != ""
    assert 0 < out.samples_done < ki.n_steps
    assert np.all(np.isnan(out.e[out.samples_done :]))
    assert np.all(np.isfinite(out.e[: out.samples_done]))
    assert out.traces["x1"].shape == (out.samples_done,)
    # the last recorded x1 is still inside the bound; the state after that sample is not
    assert np.abs(out.traces["x1"]).max() <= 1e-9


def test_nan_noise_sample_reports_nonfinite_status():
    """A NaN sensor sample at k = 100 makes u and then x NaN: STATUS_NONFINITE after 101 samples,
    e[100] = r - y is NaN (measured position), all later e are NaN."""
    cfg = _cfg(True, False)
    ki = S.prepare(cfg, cfg.controllers[0], noise_seed=0)
    noise = ki.kernel.signals.noise.copy()
    noise[100] = np.nan
    ki.kernel = ki.kernel._replace(signals=ki.kernel.signals._replace(noise=noise))
    out = S.run(ki, trace_every=1)
    assert out.status == K.STATUS_NONFINITE
    assert out.reason == K.STATUS_REASONS[K.STATUS_NONFINITE]
    assert out.samples_done == 101
    assert np.all(np.isfinite(out.e[:100]))
    assert np.all(np.isnan(out.e[100:]))
    assert np.isnan(out.traces["u"][100])
