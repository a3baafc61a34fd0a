"""Tests of npmdm_cli.models.plant and npmdm_cli.models.friction (thesis Eq. 1-3, Section 1.4.2).

References: the linear part against the exact matrix-exponential (ZOH) solution of Eq. (2a);
the friction force against Eq. (3) written out with numpy; the stiff stuck phase against the
quasi-static balance ``c x + d v + F_r(v) = 0``; the closed loop against itself with half the
RK4 step. Tolerances are stated at each test, with the measured value where it matters.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.optimize import brentq

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models.friction import (
    SIGN_ATAN,
    SIGN_EXACT,
    friction_slope_at_zero,
    sign_approx,
    stribeck_force,
)
from npmdm_cli.models.parameters import TABLE1, TABLE10, StribeckFriction
from npmdm_cli.models.plant import simulate_open_loop
from npmdm_cli.models.plant_setup import (
    RK4_STABLE_H_LAMBDA,
    SUBSTEP_SAFETY,
    pack,
    required_substeps,
    state_space,
    stiffness_eigenvalue,
)
from npmdm_cli.study import simulation as S

TS = 1e-4  # Section 1.4.1: controller sample time 0.0001 s
NO_FRICTION = StribeckFriction(coulomb_N=0.0, static_N=0.0, viscous_N_s_per_m=0.0)
FR10 = TABLE10.friction


def _linear_zoh_reference(p, x0, u, dt):
    """Exact ZOH solution of x' = A x + B u (Eq. 2a, F_r = 0) via expm([[A, B], [0, 0]] dt)."""
    a, b, _, _ = state_space(p)
    blk = np.zeros((3, 3))
    blk[:2, :2] = a
    blk[:2, 2:] = b
    e = expm(blk * dt)
    phi, gam = e[:2, :2], e[:2, 2]
    out = np.empty((u.size + 1, 2))
    out[0] = x = np.asarray(x0, dtype=float)
    for k, uk in enumerate(u):
        x = phi @ x + gam * uk
        out[k + 1] = x
    return out


def _rel_err(x, ref):
    """Largest error per state, relative to that state's largest magnitude."""
    return float(np.max(np.abs(x - ref) / np.abs(ref).max(axis=0)))


def _energy(p, x):
    return 0.5 * p.mass_kg * x[:, 1] ** 2 + 0.5 * p.stiffness_N_per_m * x[:, 0] ** 2


# ---- linear plant against the matrix exponential -------------------------------------------------


@pytest.mark.parametrize("table", [TABLE1, TABLE10], ids=["table1", "table10"])
@pytest.mark.parametrize(
    ("dt", "substeps"), [(1e-4, 1), (1e-3, 10), (1e-2, 100)], ids=["Ts", "10Ts", "100Ts"]
)
def test_open_loop_without_friction_matches_expm(table, dt, substeps):
    """RK4 with h = 1e-4 s against the exact ZOH solution: rtol 1e-9 (measured ~1e-13).

    The held input is a random sequence in the saturation range [-0.4, 0.75] over 0.5 s, the
    initial state is nonzero; the local RK4 error is (h |lambda|)^5 / 120 ~ 1e-17.
    """
    p = table.model_copy(update={"friction": NO_FRICTION})
    n = int(round(0.5 / dt))
    u = np.random.default_rng(1).uniform(-0.4, 0.75, n)
    x0 = np.array([1e-3, -2e-2])
    x = simulate_open_loop(x0, u, pack(p, SIGN_ATAN, 120.0), dt, substeps)
    ref = _linear_zoh_reference(p, x0, u, dt)
    assert _rel_err(x, ref) < 1e-9


def test_rk4_is_fourth_order():
    """Halving h divides the error by ~16 (measured 16.4 and 16.2) at dt = 1e-2 s."""
    p = TABLE10.model_copy(update={"friction": NO_FRICTION})
    dt = 1e-2
    u = np.random.default_rng(2).uniform(-0.4, 0.75, 50)
    x0 = np.array([1e-3, -2e-2])
    ref = _linear_zoh_reference(p, x0, u, dt)
    errs = [
        _rel_err(simulate_open_loop(x0, u, pack(p, SIGN_ATAN, 1.0), dt, s), ref) for s in (1, 2, 4)
    ]
    for coarse, fine in zip(errs, errs[1:], strict=False):
        assert 13.0 < coarse / fine < 19.0


def test_zero_friction_parameters_switch_friction_off():
    """With F_c = F_s = sigma = 0, Eq. (3) is zero for every v and sign mode."""
    for mode in (SIGN_EXACT, SIGN_ATAN):
        for v in (-1.0, -1e-6, 0.0, 1e-6, 1.0):
            assert stribeck_force(v, 0.0, 0.0, 0.0, 0.2, 0.2, mode, 1e4) == 0.0


# ---- friction, Eq. (3) ----------------------------------------------------------------------


def _eq3_numpy(v, fc, fs, sigma, vs, delta, sign):
    """Eq. (3): F_r = [F_c + (F_s - F_c) exp(-|v/v_s|^delta)] sign(v) + sigma v."""
    v = np.asarray(v, dtype=float)
    return (fc + (fs - fc) * np.exp(-(np.abs(v / vs) ** delta))) * sign(v) + sigma * v


VELOCITIES = [-1.0, -0.2, -0.01, -1e-4, -1e-7, 0.0, 1e-7, 1e-4, 0.01, 0.2, 1.0]


@pytest.mark.parametrize("v", VELOCITIES)
def test_stribeck_force_exact_sign_matches_eq3(v):
    """Table-10 friction with sign(): rtol 1e-14 against Eq. (3) in numpy."""
    want = _eq3_numpy(v, 2.5, 5.0, 1.0, 0.2, 0.2, np.sign)
    got = stribeck_force(v, 2.5, 5.0, 1.0, 0.2, 0.2, SIGN_EXACT, 0.0)
    assert got == pytest.approx(float(want), rel=1e-14, abs=0.0)


@pytest.mark.parametrize("k_atg", [1.0, 120.0, 1e4])
@pytest.mark.parametrize("v", VELOCITIES)
def test_stribeck_force_atan_sign_matches_eq3(v, k_atg):
    """Eq. (3) with sign(v) -> (2/pi) atan(k_atg v) (Section 1.4.2, Figure 4): rtol 1e-14."""

    def sgn(x):
        return 2.0 / np.pi * np.arctan(k_atg * x)

    want = _eq3_numpy(v, 2.5, 5.0, 1.0, 0.2, 0.2, sgn)
    got = stribeck_force(v, 2.5, 5.0, 1.0, 0.2, 0.2, SIGN_ATAN, k_atg)
    assert got == pytest.approx(float(want), rel=1e-14, abs=1e-300)


def test_stribeck_force_landmarks():
    """F_r(0+) -> F_s (static), F_r(v >> v_s) -> F_c + sigma v (Coulomb + viscous), odd in v."""
    f = lambda v: stribeck_force(v, 2.5, 5.0, 1.0, 0.2, 0.2, SIGN_EXACT, 0.0)  # noqa: E731
    # exp(-|v/vs|^0.2) -> 1 only slowly: at v = 1e-30, |v/vs|^0.2 = 1.4e-6
    assert f(1e-30) == pytest.approx(5.0, rel=1e-5)
    # at v = 1e4 v_s the Stribeck term is exp(-10^0.8) = 1.8e-3 of (F_s - F_c)
    assert f(2000.0) == pytest.approx(2.5 + 2000.0, rel=1e-5)
    for v in VELOCITIES:
        assert f(-v) == -f(v)


def test_sign_approx_exact_and_atan_limits():
    """Exact sign is +-1/0; the atan form tends to +-1 for |k v| >> 1 and is (2/pi) k v near 0."""
    assert sign_approx(3.0, SIGN_EXACT, 0.0) == 1.0
    assert sign_approx(-1e-300, SIGN_EXACT, 0.0) == -1.0
    assert sign_approx(0.0, SIGN_EXACT, 0.0) == 0.0
    for k in (1.0, 120.0, 1e7):
        # (2/pi) atan(x) = 1 - 2/(pi x) + O(x^-3): within 1e-6 of 1 at x = 1e6
        assert sign_approx(1e6 / k, SIGN_ATAN, k) == pytest.approx(1.0, abs=1e-6)
        assert sign_approx(-1e6 / k, SIGN_ATAN, k) == pytest.approx(-1.0, abs=1e-6)
        # linear near zero: (2/pi) k v (1 - (k v)^2 / 3)
        v = 1e-6 / k
        assert sign_approx(v, SIGN_ATAN, k) == pytest.approx(2.0 / math.pi * k * v, rel=1e-11)
        assert sign_approx(0.0, SIGN_ATAN, k) == 0.0
    xs = np.linspace(-5, 5, 101)
    ys = np.array([sign_approx(x, SIGN_ATAN, 3.0) for x in xs])
    assert np.all(np.diff(ys) > 0) and np.all(np.abs(ys) < 1.0)
    # the atan form converges to the exact sign pointwise as k_atg grows
    for v in (-0.3, -1e-3, 1e-3, 0.3):
        assert sign_approx(v, SIGN_ATAN, 1e9) == pytest.approx(
            sign_approx(v, SIGN_EXACT, 0.0), abs=1e-5
        )


def test_friction_slope_at_zero():
    """dF_r/dv at 0 = F_s (2/pi) k_atg + sigma; central difference at h = 1e-12/k_atg within 1 %
    (the Stribeck factor exp(-|h/v_s|^0.2) is 0.99 there, not 1: the cusp of |v|^0.2)."""
    for k in (1.0, 120.0, 1e4):
        slope = friction_slope_at_zero(5.0, 1.0, SIGN_ATAN, k)
        assert slope == pytest.approx(5.0 * 2.0 / math.pi * k + 1.0, rel=1e-15)
        h = 1e-12 / k
        fd = (
            stribeck_force(h, 2.5, 5.0, 1.0, 0.2, 0.2, SIGN_ATAN, k)
            - stribeck_force(-h, 2.5, 5.0, 1.0, 0.2, 0.2, SIGN_ATAN, k)
        ) / (2 * h)
        assert fd == pytest.approx(slope, rel=1e-2)
    assert math.isinf(friction_slope_at_zero(5.0, 1.0, SIGN_EXACT, 1.0))


# ---- substeps and RK4 stability ---------------------------------------------------------------


def test_required_substeps_formula_and_growth():
    """n = ceil(Ts |lambda_max| / (0.5 * 2.785)), non-decreasing in k_atg, ~linear for large k_atg."""
    katgs = [1.0, 10.0, 120.0, 1e3, 1e4, 1e5, 1e6, 1e7]
    ns = [required_substeps(TABLE10, SIGN_ATAN, k, TS) for k in katgs]
    assert ns[0] == 1 and all(n >= 1 for n in ns)
    assert all(b >= a for a, b in zip(ns, ns[1:], strict=False))
    assert ns[-1] > ns[-2] > ns[-3] > 1
    # for large k_atg the friction slope dominates: |lambda| ~ F_s (2/pi) k_atg / m
    assert ns[-1] / ns[-2] == pytest.approx(10.0, rel=0.01)
    for k, n in zip(katgs, ns, strict=False):
        lam = stiffness_eigenvalue(TABLE10, SIGN_ATAN, k)
        assert n == max(1, math.ceil(TS * lam / (SUBSTEP_SAFETY * RK4_STABLE_H_LAMBDA)))
        assert TS / n * lam <= SUBSTEP_SAFETY * RK4_STABLE_H_LAMBDA
    # k_atg = 1e7: slope 5 * (2/pi) * 1e7 + 1 + 15 = 3.18e7 N s/m, /1.7 kg -> 1.87e7 1/s -> 1345
    assert ns[-1] == 1345
    # the exact sign and the friction-free plant need only the linear part (1 substep at Ts)
    assert required_substeps(TABLE10, SIGN_EXACT, 1.0, TS) == 1
    p0 = TABLE10.model_copy(update={"friction": NO_FRICTION})
    assert required_substeps(p0, SIGN_ATAN, 1e7, TS) == 1


@settings(max_examples=20, deadline=None)
@given(
    log_katg=st.floats(0.0, 7.0),
    v0=st.floats(1e-4, 0.1) | st.floats(-0.1, -1e-4),
    x0=st.floats(-1e-3, 1e-3),
)
def test_free_decay_with_auto_substeps_is_finite_and_dissipative(log_katg, v0, x0):
    """k_atg in [1, 1e7], auto substeps, u = 0: the state stays finite and the energy
    m v^2/2 + c x^2/2 never grows from one sample to the next (friction and damping only take
    energy out; tolerance 1e-12 relative, measured: it strictly decreases)."""
    k = 10.0**log_katg
    n = required_substeps(TABLE10, SIGN_ATAN, k, TS)
    x = simulate_open_loop(np.array([x0, v0]), np.zeros(300), pack(TABLE10, SIGN_ATAN, k), TS, n)
    assert np.all(np.isfinite(x))
    e = _energy(TABLE10, x)
    assert np.all(np.diff(e) <= 1e-12 * e[:-1])
    assert e[-1] < e[0]


def _creep_velocity(x1, k_atg):
    """Quasi-static balance of the stuck phase: c x1 + d v + F_r(v) = 0 (m v' ~ 0)."""
    f = lambda v: (  # noqa: E731
        TABLE10.stiffness_N_per_m * x1
        + TABLE10.damping_N_s_per_m * v
        + stribeck_force(v, FR10.coulomb_N, FR10.static_N, FR10.viscous_N_s_per_m,
                         FR10.stribeck_velocity_m_per_s, FR10.shape_factor, SIGN_ATAN, k_atg)
    )  # fmt: skip
    return brentq(f, -1e-2, 1e-2, xtol=1e-300, rtol=1e-14)


@pytest.mark.parametrize("k_atg", [1e5, 1e6])
def test_auto_substeps_resolve_the_stiff_stuck_phase(k_atg):
    """After sticking (v0 = 0.05 m/s, 0.1 s) the mass creeps at the quasi-static velocity.

    With the auto substeps the final velocity matches the balance c x + d v + F_r(v) = 0 to 1e-5
    (measured 6e-9 and 6e-11) and doubling the substeps changes nothing (1e-6). With a third of
    them RK4 does not blow up (the atan slope only holds for |v| < 1/k_atg, beyond it the
    instability saturates) but the creep velocity is wrong: measured ~5x off, sign flipped.
    """
    pp = pack(TABLE10, SIGN_ATAN, k_atg)
    n = required_substeps(TABLE10, SIGN_ATAN, k_atg, TS)
    u = np.zeros(1000)
    x = simulate_open_loop(np.array([0.0, 0.05]), u, pp, TS, n)
    x2n = simulate_open_loop(np.array([0.0, 0.05]), u, pp, TS, 2 * n)
    v_q = _creep_velocity(x[-1, 0], k_atg)
    assert x[-1, 1] == pytest.approx(v_q, rel=1e-5)
    assert x2n[-1, 1] == pytest.approx(x[-1, 1], rel=1e-6)
    few = simulate_open_loop(np.array([0.0, 0.05]), u, pp, TS, max(1, n // 3))
    assert np.all(np.isfinite(few))
    assert abs(few[-1, 1] / v_q - 1.0) > 1.0


def test_exact_sign_chatter_is_bounded_by_h_Fs_over_m():
    """Exact sign, 1 substep: after sticking, |v| chatters below h F_s / m (2.9e-4 m/s),
    as required_substeps's docstring claims (measured 1.5e-4); the run stays finite."""
    pp = pack(TABLE10, SIGN_EXACT, 1.0)
    bound = TS * FR10.static_N / TABLE10.mass_kg
    for v0 in (0.05, -0.02, 1e-3):
        x = simulate_open_loop(np.array([0.0, v0]), np.zeros(5000), pp, TS, 1)
        assert np.all(np.isfinite(x))
        assert np.abs(x[2000:, 1]).max() <= bound
        assert np.abs(x[:, 0]).max() < 1e-3  # stuck within F_s / c = 14 mm, in fact < 0.5 mm


# ---- substep convergence in a friction-dominated closed loop ----------------------------------------


def _friction_case(substeps):
    """Table-10 plant, k_atg = 1e4, sine 1 mm at 0.2 Hz for 2 s, PI-SFC, no noise."""
    return ExperimentConfig(
        duration_s=2.0,
        controllers=["pi_sfc"],
        reference={"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 0.2},
        plant={"parameters": "table10", "k_atg": 1e4, "substeps": substeps},
        sensor={"noise_std_m": 0.0},
    )


def test_halving_the_substep_does_not_change_the_rmse():
    """RMSE with n (auto = 2) and 2n substeps differ by < 1 % (the brief's bound); measured
    1.6e-11 relative, so we assert 1e-6. Friction dominates: F_s = 5 N vs c r = 0.35 N."""
    n = required_substeps(TABLE10, SIGN_ATAN, 1e4, TS)
    assert n == 2
    rmse = {}
    for s in (n, 2 * n):
        cfg = _friction_case(s)
        ki = S.prepare(cfg, cfg.controllers[0], noise_seed=0)
        assert ki.substeps == s
        out = S.run(ki)
        assert out.status == 0
        rmse[s] = float(np.sqrt(np.mean(out.e**2)))
    assert rmse[n] > 1e-6  # a real tracking error (~16 um), not a trivially converged zero
    assert abs(rmse[2 * n] / rmse[n] - 1.0) < 1e-6


def test_explicit_substeps_below_the_bound_are_rejected():
    """ExperimentConfig refuses plant.substeps below required_substeps (k_atg = 1e6 needs 135)."""
    with pytest.raises(ValueError, match="RK4 stability bound"):
        ExperimentConfig(
            duration_s=0.1,
            controllers=["pi_sfc"],
            reference={"kind": "constant"},
            plant={"k_atg": 1e6, "substeps": 10},
        )
