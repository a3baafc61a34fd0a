"""Tests of the simple noise-reduction DOB (SNR-DOB, thesis Chapter 6, Figures 59-60).

The thesis gives only the filters, ``Q_n = 2/(tau s + 2)`` and ``Q_d = 2/((tau s + 2)(tau s + 1))``
with ``tau = 1/w_c``; the structure is our reconstruction (estimators.snr_dob_ss):

* ``d_hat = Q_d (P_n^-1 y - u)`` (replaces the classical ``Q``), ``u = u_n - u_ad - d_hat``;
* the controller gets ``y_hat = P_n (u + d_hat) + Q_n (y - P_n (u + d_hat))``, i.e.
  ``y_hat = F y + (1 - F) P_n u`` with ``F = Q_n + (1 - Q_n) Q_d``.

Checked here: the realisation against these formulas (scipy.signal.freqresp and a direct
evaluation), the inner-loop algebra with ``P = P_n`` (nominal recovery, disturbance and noise
paths), the discrete filter the kernel gets, constant-disturbance rejection in closed loop,
the start at rest, the noise result (honest: barely better than the classical DOB) and the
Figure-60 config.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.control.dob import DOB_KINDS, DOB_SNR
from npmdm_cli.engine import codes as K
from npmdm_cli.models.estimators import SNR_DOB_Y_STATES, discretise_snr_dob, snr_dob_ss
from npmdm_cli.models.parameters import TABLE1, TABLE10
from npmdm_cli.study import simulation as S
from npmdm_cli.study.matrix import expand

WC = 1000.0  # rad/s, Section 1.4.7
TAU = 1.0 / WC
TS = 1e-4
W = np.geomspace(0.1, 1e5, 60)  # rad/s
CONFIG = Path(__file__).resolve().parents[3] / "configs" / "snr_dob_fig60.yaml"


def _gain(p):
    return p.motor_constant_N_per_A * p.resistance_coefficient


def _pn(p, s):
    return _gain(p) / (p.mass_kg * s**2 + p.damping_N_s_per_m * s + p.stiffness_N_per_m)


def _qn(s):
    return 2.0 / (TAU * s + 2.0)


def _qd(s):
    return 2.0 / ((TAU * s + 2.0) * (TAU * s + 1.0))


def _refs(p, s):
    """``[[d_hat/y, d_hat/u], [y_hat/y, y_hat/u]]`` from the formulas."""
    qn, qd, pn = _qn(s), _qd(s), _pn(p, s)
    f = qn + (1.0 - qn) * qd
    return [[qd / pn, -qd], [f, (1.0 - qn) * (1.0 - qd) * pn]]


def _cfr(a, b, c, d, s):
    """Continuous 2x2 frequency response straight from the matrices, shape (len(s), 2, 2)."""
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(ss * eye - a, b) + d for ss in s])


def _dfr(a, b, c, d, w, ts=TS):
    z = np.exp(1j * w * ts)
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(zz * eye - a, b) + d for zz in z])


# ---- continuous realisation ---------------------------------------------------------------------


@pytest.mark.parametrize("table", [TABLE1, TABLE10], ids=["table1", "table10"])
def test_realisation_matches_formulas_scipy(table):
    """scipy.signal.freqresp of every input/output pair vs the formulas. rtol 1e-4: scipy goes
    through ss2tf, whose polynomial form loses digits where u -> y_hat ~ s^2 at 0.1 rad/s
    (measured 3e-5 there, <= 1e-9 elsewhere; the direct evaluation below holds 1e-9).
    Each input drives its own 5 states (y: 0-4, u: 5-9)."""
    a, b, c, d = snr_dob_ss(table, WC)
    ref = _refs(table, 1j * W)
    ny = SNR_DOB_Y_STATES
    blocks = {0: slice(0, ny), 1: slice(ny, a.shape[0])}
    for j, sl in blocks.items():
        for i in range(2):
            sys = (a[sl, sl], b[sl, j : j + 1], c[i : i + 1, sl], d[i : i + 1, j : j + 1])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", signal.BadCoefficients)
                _, h = signal.freqresp(sys, W)
            np.testing.assert_allclose(h, ref[i][j], rtol=1e-4, err_msg=f"output {i}, input {j}")


@pytest.mark.parametrize("table", [TABLE1, TABLE10], ids=["table1", "table10"])
def test_realisation_matches_formulas_exact(table):
    """The same, evaluated as C (sI - A)^-1 B + D on the full 10-state realisation (1e-9)."""
    h = _cfr(*snr_dob_ss(table, WC), 1j * W)
    ref = _refs(table, 1j * W)
    for i in range(2):
        for j in range(2):
            np.testing.assert_allclose(h[:, i, j], ref[i][j], rtol=1e-9)


def test_thesis_filters_and_relative_degrees():
    """u -> d_hat is -Q_d as printed; y_hat is strictly proper in y (F ~ Q_n at high frequency,
    relative degree 1) and in u; d_hat's y path is biproper with D = 2 m / (k_m k_r tau^2)."""
    a, b, c, d = snr_dob_ss(TABLE1, WC)
    s = 1j * W
    h = _cfr(a, b, c, d, s)
    np.testing.assert_allclose(h[:, 0, 1], -2.0 / ((TAU * s + 2.0) * (TAU * s + 1.0)), rtol=1e-9)
    hi = W >= 40 * WC
    assert np.all(np.abs(h[hi, 1, 0] / _qn(s[hi]) - 1.0) < 0.03)
    assert d[1, 0] == 0.0 and d[1, 1] == 0.0 and d[0, 1] == 0.0
    assert d[0, 0] == pytest.approx(2.0 * TABLE1.mass_kg / (_gain(TABLE1) * TAU**2), rel=1e-12)
    # low-pass of the noise seen by the controller: |F| falls as 1/w above w_c
    assert abs(h[-1, 1, 0]) < 2.0 / (TAU * W[-1]) * 1.01


def test_inner_loop_with_nominal_plant():
    """Close the inner loop around P = P_n: y = P_n (u + d), y_m = y + n, u = u_c - d_hat.

    Derived (continuous): u_c -> y and u_c -> y_hat are P_n (nominal recovery at all
    frequencies); d -> y = P_n (1 - Q_d); n -> y = -Q_d; d -> y_hat - y = -(1 - Q_n)(1 - Q_d) P_n;
    n -> y_hat - y = F. So at low frequency d is rejected and y_hat = y.
    """
    s = 1j * W
    h = _cfr(*snr_dob_ss(TABLE1, WC), s)
    pn, qn, qd = _pn(TABLE1, s), _qn(s), _qd(s)
    f = qn + (1.0 - qn) * qd
    got = {"uc": [], "d": [], "n": []}
    for k in range(len(W)):
        h00, h01, h10, h11 = h[k, 0, 0], h[k, 0, 1], h[k, 1, 0], h[k, 1, 1]
        # unknowns [u, y]: u (1 + h01) + h00 y = u_c - h00 n ;  y - P_n u = P_n d
        m = np.array([[1.0 + h01, h00], [-pn[k], 1.0]])
        for name, rhs_uc, rhs_d, rhs_n in (("uc", 1, 0, 0), ("d", 0, 1, 0), ("n", 0, 0, 1)):
            rhs = np.array([rhs_uc - h00 * rhs_n, pn[k] * rhs_d])
            u, y = np.linalg.solve(m, rhs)
            yhat = h10 * (y + rhs_n) + h11 * u
            got[name].append((y, yhat))
    g = {k: np.array(v) for k, v in got.items()}
    np.testing.assert_allclose(g["uc"][:, 0], pn, rtol=1e-8)
    np.testing.assert_allclose(g["uc"][:, 1], pn, rtol=1e-8)
    np.testing.assert_allclose(g["d"][:, 0], pn * (1.0 - qd), rtol=1e-7)
    np.testing.assert_allclose(g["d"][:, 1] - g["d"][:, 0], -(1 - qn) * (1 - qd) * pn, rtol=1e-6)
    np.testing.assert_allclose(g["n"][:, 0], -qd, rtol=1e-8)
    np.testing.assert_allclose(g["n"][:, 1] - g["n"][:, 0], f, rtol=1e-8)
    low = W < 1.0
    assert np.all(np.abs(g["d"][low, 0] / pn[low]) < 2e-3)  # |1 - Q_d| ~ 1.5 tau w


# ---- the discrete filter the kernel gets --------------------------------------------------------


def _kernel_snr():
    cfg = ExperimentConfig(
        duration_s=0.01, controllers=["pi_sfc"], reference={"kind": "constant"}, dob={"kind": "snr"}
    )
    inp = S.prepare(cfg, cfg.controllers[0], noise_seed=0)
    return (inp, *inp.kernel.filters.dob)


def test_kernel_gets_the_discrete_snr_dob():
    """Shapes (10, 10), (10, 2), (2, 10), (2, 2); C_DOB = 2; no u feed-through (the kernel only
    has the previous u); DC gains P_n(0)^-1, -1 for d_hat and 1, 0 for y_hat; y -> y_hat within
    1 % of F (magnitude, and 1e-3 rad in phase: no extra Ts/2 delay) up to 0.1 Nyquist (Tustin);
    u -> y_hat within 1 % of (1 - F) P_n (ZOH)."""
    inp, a, b, c, d = _kernel_snr()
    assert a.shape == (10, 10) and b.shape == (10, 2) and c.shape == (2, 10) and d.shape == (2, 2)
    assert inp.kernel.run["dob"] == DOB_SNR
    assert np.all(d[:, 1] == 0.0)
    assert np.abs(np.linalg.eigvals(a)).max() < 1.0
    dc = c @ np.linalg.solve(np.eye(10) - a, b) + d
    pn0 = TABLE1.stiffness_N_per_m / _gain(TABLE1)
    np.testing.assert_allclose(dc, [[pn0, -1.0], [1.0, 0.0]], rtol=1e-9, atol=1e-12)
    w = np.geomspace(2 * np.pi * 0.1, 0.1 * np.pi / TS, 40)
    h = _dfr(a, b, c, d, w)
    ref = _refs(TABLE1, 1j * w)
    assert np.all(np.abs(np.abs(h[:, 1, 0]) / np.abs(ref[1][0]) - 1.0) < 1e-2)
    assert np.all(np.abs(np.angle(h[:, 1, 0] / ref[1][0]))[w < 2 * np.pi * 10] < 1e-3)
    assert np.all(np.abs(np.abs(h[:, 1, 1]) / np.abs(ref[1][1]) - 1.0) < 1e-2)


def test_all_zoh_would_delay_the_measurement():
    """Why the y path is Tustin: all-ZOH delays y -> y_hat by ~Ts/2 at low frequency."""
    a, b, c, d = snr_dob_ss(TABLE1, WC)
    w = np.array([2 * np.pi * 1.0])
    ref = _refs(TABLE1, 1j * w)[1][0]
    for method, delay in (("bilinear", 0.0), ("zoh", TS / 2)):
        f = discretise_snr_dob((a, b, c, d), TS, y_method=method)
        h = _dfr(f.A, f.B, f.C, f.D, w)[0, 1, 0]
        extra = -np.angle(h / ref[0]) / w[0]
        assert extra == pytest.approx(delay, abs=0.02 * TS)


# ---- closed loop -------------------------------------------------------------------------------


def _cfg(kind, **kw):
    base = dict(
        duration_s=2.0,
        plant={"parameters": "table10"},
        design={"parameters": "table1"},
        sensor={"noise_std_m": 0.0},
        dob={"kind": kind, "cutoff_rad_s": WC},
        controllers=["pi_sfc"],
        reference={"kind": "constant"},
        metrics={"position": "true"},
    )
    base.update(kw)
    return ExperimentConfig(**base)


@pytest.mark.parametrize("kind", ["classical", "snr"])
def test_constant_force_is_estimated_and_rejected(kind):
    """Low-frequency recovery: a constant external force F (friction off, r = 0, no noise) is
    estimated as the input-equivalent disturbance, u_dob -> F/(k_m k_r) of the true plant,
    the nominal control u_n -> 0 (the DOB, not the integrator, carries it) and x1 -> 0.
    (The SNR-DOB settles more slowly: its y_hat carries the nominal model's open-loop modes,
    ~exp(-t d/(2m)); x1 is 1e-8 m at 1 s, 4e-11 m at 3 s.)"""
    force = 0.5
    friction = {"coulomb_N": 0.0, "static_N": 0.0, "viscous_N_s_per_m": 0.0}
    cfg = _cfg(
        kind,
        duration_s=3.0,
        plant={"parameters": "table10", "external_force_N": force, "friction": friction},
    )
    inp = S.prepare(cfg, cfg.controllers[0], 0)
    out = S.run(inp, trace_every=1)
    tr = out.traces
    assert out.status == K.STATUS_OK
    assert tr["u_dob"][-1] == pytest.approx(force / _gain(TABLE10), rel=1e-6)
    assert abs(tr["u_n"][-1]) < 1e-9
    assert abs(tr["x1"][-1]) < 1e-10
    assert np.abs(tr["x1"]).max() < 1e-6


@pytest.mark.parametrize(("kind", "udob_bound"), [("snr", 1e-9), ("classical", 2e-4)])
def test_dob_starts_at_rest_on_the_initial_position(kind, udob_bound):
    """x0 = 1 mm, r = 1 mm: the DOB's states start at rest (u_dob = 0, y_hat = x0 for the
    SNR-DOB), so the stage stays within 0.1 um; from zero states the first sample would see
    the DOB's direct gain times x0 (2.7e5 * 1e-3 for the classical DOB) and kick it by ~50 um."""
    kw = dict(
        duration_s=0.5,
        plant={"parameters": "table10", "initial_state": [1e-3, 0.0]},
        reference={"kind": "constant", "value_m": 1e-3},
    )
    cfg = _cfg(kind, **kw)
    inp = S.prepare(cfg, cfg.controllers[0], 0)
    out = S.run(inp, trace_every=1)
    # classical: the Tustin DOB's small direct u term (-2.3e-3) meets u_prev = 0 on sample 0
    assert abs(out.traces["u_dob"][0]) < udob_bound
    assert np.abs(out.e).max() < 1e-7


@pytest.mark.parametrize("ctrl", ["pi_sfc", "dfmrac"])
def test_noise_only_true_position(ctrl):
    """Noise only (r = 0, sigma = 1 nm, 2 s, same noise), RMS of the true-position error after
    0.5 s. Honest result: the SNR-DOB is barely better than the classical DOB (measured
    0.2 % lower with the PI-SFC, 2 % with the DFMRAC), and both pass more noise to the stage than
    no DOB (~0.18-0.20 nm vs ~0.28-0.30 nm): the noise reaches the stage mainly through the DOB
    path (-Q n, -Q_d n with |Q_d| >= |Q|), which the SNR-DOB does not reduce; what it does cut
    is the noise the controller sees (velocity-estimate noise 2.9x lower)."""
    rms, vnoise = {}, {}
    for kind in ("none", "classical", "snr"):
        cfg = _cfg(kind, sensor={"noise_std_m": 1e-9}, controllers=[ctrl])
        out = S.run(S.prepare(cfg, cfg.controllers[0], 7), trace_every=1)
        assert out.status == K.STATUS_OK
        rms[kind] = np.sqrt(np.mean(out.e[5000:] ** 2))
        vnoise[kind] = np.std(out.traces["v_hat"][5000:])
    assert rms["snr"] < rms["classical"]
    assert rms["snr"] > 0.95 * rms["classical"]
    assert rms["none"] < 0.8 * min(rms["classical"], rms["snr"])
    assert vnoise["snr"] < vnoise["classical"] / 2.5


# ---- the Figure-60 config -----------------------------------------------------------------------


def test_fig60_config_validates_and_runs():
    """configs/snr_dob_fig60.yaml: DFMRAC, dob.kind swept over classical and snr, no table;
    both runs (cut to 0.2 s) finish."""
    raw, lines = load_yaml(CONFIG)
    runs = expand(raw, str(CONFIG), lines)
    assert [r.swept for r in runs] == [{"dob.kind": "classical"}, {"dob.kind": "snr"}]
    assert all(r.controller == "dfmrac" for r in runs)
    assert runs[0].scenario.table is None
    assert runs[0].scenario.sensor.noise_std_m == 1e-9
    assert runs[0].scenario.plant.parameters == "table10"
    for r in runs:
        scen = r.scenario.model_copy(update={"duration_s": 0.2})
        inp = S.prepare(scen, r.ctrl, r.noise_seed)
        assert inp.kernel.run["dob"] == DOB_KINDS[scen.dob.kind]
        out = S.run(inp)
        assert out.status == K.STATUS_OK and np.isfinite(out.e).all()
