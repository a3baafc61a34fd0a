"""Adaptive laws in the compiled kernel: drift, exact recursions, discretisation, validation.

Chapter 2 (MRAC, Eq. 39-97) and Chapter 3 (DFMRAC, Eq. 98-185) of the thesis. Every adaptive
controller is ``u_ad = W^T phi`` with ``s = (x~ - x_m)^T P B~``; the laws are

* integral (Eq. 62):        ``W[k+1] = W[k] + Ts Gamma phi[k] s[k]`` after ``u_ad[k] = W[k]^T phi[k]``;
* derivative-free (Eq. 102): ``W[k] = Omega W[k-N] + K phi[k] s[k]``, used in ``u_ad[k]``;
* sigma / e-modification (implicit leakage) and projection (baselines).

Numbers quoted in the comments were measured with Ts = 1e-4 s on this kernel.

The Lyapunov function and the convergence on a linear plant (and the reference model
they need) are in ``test_adaptive_lyapunov.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import presets as C
from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws.options import OBSERVER_PRESETS
from npmdm_cli.study import simulation

TS = 1e-4
EPS = np.finfo(float).eps


def run(cfg: ExperimentConfig, seed: int = 0, every: int = 1):
    inputs = simulation.prepare(cfg, cfg.controllers[0], seed)
    return inputs, simulation.run(inputs, trace_every=every)


def drift_cfg(controller: dict | str, duration_s: float) -> ExperimentConfig:
    """Section 4.2: Table-10 plant, Table-1 design, 100 nm sine at 5 rad/s, 1 nm noise."""
    return ExperimentConfig(
        duration_s=duration_s,
        sensor={"noise_std_m": 1e-9},
        controllers=[controller],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 5 / (2 * math.pi)},
    )


def short_cfg(controller: dict | str, duration_s: float = 0.2) -> ExperimentConfig:
    """The drift set-up, short: friction, noise and every regressor are exercised."""
    return drift_cfg(controller, duration_s)


# 1. weight drift: the thesis's central claim


def _max_abs(w: np.ndarray, lo: float, hi: float) -> np.ndarray:
    n = w.shape[0]
    return np.abs(w[int(lo * n) : int(hi * n)]).max(axis=0)


def test_mrac_weights_drift_dfmrac_weights_stay_bounded():
    """Figures 11-13, 17-19: 120 s of the Section 4.2 set-up (trace every 10 ms, ~1 s per run).

    new MRAC: |W1|, |W2| (and the friction weights W4, W5) grow linearly in time; measured over
    noise seeds 0-4: max over the last quarter / max over the first quarter = 3.99-4.03 (4 is
    exact linear growth), max over the second half / max over the first 10 % = 9.8-10.4; W3
    (the constant) does not drift (0.9-1.2). Thresholds: > 3 and > 5.
    DFMRAC: max over the second half / max over the first 10 % = 0.87-1.50 for all five
    weights (the max of a stationary signal grows slowly with the window). Threshold: <= 2.
    The drift is there without noise too (W1: 1.5e-15 at 120 s): the mean of phi s is not zero.

    The direction is the law's, Eq. (62): the drift of W2, W4, W5 over the run equals
    ``Ts Gamma sum(phi s)`` estimated from the traced samples (every 100th, so times 100);
    measured ratio 0.983-0.986, tolerance 0.8-1.25 (a flipped sign gives -1). DFMRAC's W
    follows ``K phi s`` of Eq. (102): their correlation is 0.60-0.62 for every weight
    (threshold 0.3; a flipped sign makes it negative).
    """
    in_m, mrac = run(drift_cfg("new_mrac", 120.0), seed=0, every=100)
    in_d, df = run(drift_cfg("dfmrac", 120.0), seed=0, every=100)
    assert mrac.status == 0 and df.status == 0
    w = mrac.traces["W"]
    drifting = [0, 1, 3, 4]  # W1, W2, W4, W5
    q_ratio = _max_abs(w, 0.75, 1.0) / _max_abs(w, 0.0, 0.25)
    h_ratio = _max_abs(w, 0.5, 1.0) / _max_abs(w, 0.0, 0.1)
    assert (q_ratio[drifting] > 3).all(), q_ratio
    assert (h_ratio[drifting] > 5).all(), h_ratio
    # a positive trend: |W1| and |W2| grow monotonically from one 30 s quarter to the next
    quarters = np.array([_max_abs(w, q / 4, (q + 1) / 4) for q in range(4)])
    assert (np.diff(quarters[:, :2], axis=0) > 0).all(), quarters
    tr = mrac.traces
    predicted = TS * in_m.kernel.law.gain * 100 * np.sum(tr["phi"] * tr["s"][:, None], axis=0)
    along = (w[-1] - w[0])[[1, 3, 4]] / predicted[[1, 3, 4]]
    assert ((along > 0.8) & (along < 1.25)).all(), along
    wd = df.traces["W"]
    kps = in_d.kernel.law.gain * df.traces["phi"] * df.traces["s"][:, None]
    corr = np.array([np.corrcoef(wd[:, i], kps[:, i])[0, 1] for i in range(wd.shape[1])])
    assert (corr > 0.3).all(), corr
    df_ratio = _max_abs(wd, 0.5, 1.0) / _max_abs(wd, 0.0, 0.1)
    assert (df_ratio <= 2.0).all(), df_ratio
    # the tracking is the same: the drift is in the weights, not (yet) in the error
    rmse = [float(np.sqrt(np.mean(o.e**2))) for o in (mrac, df)]
    assert rmse[0] == pytest.approx(rmse[1], rel=0.05)


# 2. derivative-free law: exact recursion

W0_DF = [5e-14, -3e-12, 4e-5, 2e-10, -1e-9]  # the magnitudes of Figure 13's weights


def test_dfmrac_omega_zero_is_k_phi_s():
    """Eq. (102) with Omega = 0: W[k] = K phi[k] s[k] at every sample (it is used in u_ad[k])."""
    cfg = short_cfg({"preset": "dfmrac", "omega": [0.0] * 5})
    inputs, out = run(cfg)
    assert out.status == 0
    tr = out.traces
    k = inputs.kernel.law.gain
    np.testing.assert_array_equal(k, C.K2)
    assert np.abs(tr["s"]).max() > 0
    np.testing.assert_allclose(tr["W"], k * tr["phi"] * tr["s"][:, None], rtol=1e-12, atol=0)
    np.testing.assert_allclose(tr["u_ad"], np.sum(tr["W"] * tr["phi"], axis=1), rtol=1e-12)


def test_dfmrac_delayed_recursion():
    """Eq. (102)-(104) with tau = N = 3 samples, Omega = 0.8, W(0..-N) = w0:
    W[k] = 0.8 W[k-N] + K phi[k] s[k] (k >= N) and W[k] = 0.8 w0 + K phi[k] s[k] (k < N)."""
    n_delay, omega = 3, 0.8
    cfg = short_cfg(
        {
            "preset": "dfmrac",
            "omega": [omega] * 5,
            "delay_samples": n_delay,
            "initial_weights": W0_DF,
        }
    )
    inputs, out = run(cfg)
    assert out.status == 0
    tr = out.traces
    w, kps = tr["W"], inputs.kernel.law.gain * tr["phi"] * tr["s"][:, None]
    np.testing.assert_allclose(w[n_delay:], omega * w[:-n_delay] + kps[n_delay:], rtol=1e-12)
    np.testing.assert_allclose(w[:n_delay], omega * np.array(W0_DF) + kps[:n_delay], rtol=1e-12)
    # the delay matters: the one-sample recursion does not hold
    assert not np.allclose(w[1:], omega * w[:-1] + kps[1:], rtol=1e-6)


# 3. every preset runs; vanishing gains give the PI-SFC

ADAPTIVE = [p for p, (law, *_r) in C.PRESETS.items() if law != "none"]


@pytest.fixture(scope="module")
def pi_sfc_error() -> np.ndarray:
    _, out = run(short_cfg("pi_sfc"))
    assert out.status == 0
    return out.e


@pytest.mark.parametrize("preset", list(C.PRESETS))
def test_every_preset_runs(preset):
    """Every preset tracks the 100 nm sine: after the first 50 ms the error stays below 5 % of
    the amplitude (measured 3.2-3.4 nm for all presets, mostly the 1 nm sensor noise), where a
    stage at rest would leave ``|r|`` itself, up to 84 nm."""
    inputs, out = run(short_cfg(preset), every=10)
    assert out.status == 0, out.reason
    assert out.samples_done == inputs.n_steps == 2000
    assert np.isfinite(out.e).all() and np.isfinite(out.w_final).all()
    assert out.w_final.shape == (len(C.PRESETS[preset][1]),)
    amplitude = 1e-7  # short_cfg's reference
    settled = out.e[int(0.05 / TS) :]
    assert np.abs(settled).max() < 0.05 * amplitude, np.abs(settled).max()


@pytest.mark.parametrize(
    "preset,omega_zero",
    [(p, False) for p in ADAPTIVE]
    + [(p, True) for p in ADAPTIVE if C.PRESETS[p][0] == "derivative_free"],
)
def test_vanishing_gains_reproduce_pi_sfc(preset, omega_zero, pi_sfc_error):
    """Gains 1e-30 (the validator needs > 0): W ~ 1e-30 phi s, u_ad ~ 1e-40, so the error
    equals the PI-SFC's (same noise seed) to rounding. Measured: bitwise identical."""
    nf = len(C.PRESETS[preset][1])
    ctrl: dict = {"preset": preset, "gains": [1e-30] * nf}
    if omega_zero:
        ctrl["omega"] = [0.0] * nf
    _, out = run(short_cfg(ctrl))
    assert out.status == 0
    assert np.abs(out.w_final).max() < 1e-25
    if preset in OBSERVER_PRESETS:  # -- observer: the output-feedback PI-SFC's error
        pi_sfc_error = run(short_cfg({"preset": "pi_sfc", "observer": {}}))[1].e
    scale = np.abs(pi_sfc_error).max()
    np.testing.assert_allclose(out.e, pi_sfc_error, rtol=0, atol=1e-12 * scale)


# 4. discretisation of the integral laws


@pytest.mark.parametrize(
    "ctrl",
    [
        {"preset": "old_mrac", "features": ["one"], "gains": [3e5]},
        {"preset": "new_mrac"},
    ],
    ids=["one", "new_mrac"],
)
def test_integral_law_is_forward_euler(ctrl):
    """W[k+1] - W[k] = Ts Gamma phi[k] s[k] (Eq. 62, forward Euler), with u_ad[k] = W[k]^T phi[k]."""
    inputs, out = run(short_cfg(ctrl))
    assert out.status == 0
    tr = out.traces
    w, phi, s = tr["W"], tr["phi"], tr["s"]
    step = TS * inputs.kernel.law.gain * phi[:-1] * s[:-1, None]
    assert np.abs(step).max(axis=0).min() > 0
    # exact up to the rounding of W[k] + step (a few ulps of |W|)
    tol = 4 * EPS * np.abs(w).max(axis=0) + 1e-12 * np.abs(step)
    assert (np.abs(np.diff(w, axis=0) - step) <= tol).all()
    np.testing.assert_array_equal(w[0], 0.0)
    np.testing.assert_allclose(tr["u_ad"], np.sum(w * phi, axis=1), rtol=1e-12, atol=1e-300)
    if ctrl.get("features") == ["one"]:
        np.testing.assert_array_equal(phi[:, 0], 1.0)


@pytest.mark.parametrize("law", ["sigma", "e_mod"])
def test_leakage_laws_are_implicit_euler(law):
    """As documented in controllers.py: W[k+1] = (W[k] + Ts G phi s) / (1 + Ts G leak),
    leak = sigma or mu |s|."""
    ctrl = {"preset": "new_mrac", "law": law, **({"sigma": 0.1} if law == "sigma" else {"mu": 1e6})}
    inputs, out = run(short_cfg(ctrl))
    assert out.status == 0
    tr = out.traces
    w, phi, s = tr["W"], tr["phi"], tr["s"]
    g = inputs.kernel.law.gain
    leak = 0.1 if law == "sigma" else 1e6 * np.abs(s[:-1, None])
    pred = (w[:-1] + TS * g * phi[:-1] * s[:-1, None]) / (1.0 + TS * g * leak)
    np.testing.assert_allclose(w[1:], pred, rtol=1e-12, atol=1e-300)


# 5. robust baselines bound the drift

# new MRAC with Gamma_2 raised from 10 to 1e8 so that the drifting W2 dominates |W| (with the
# Table-12 gains |W| is W3 ~ 2e-5, which does not drift)
DRIFT_GAINS = [10.0, 1e8, 1e6, 1e2, 1e2]
W_MAX = 3e-5  # below the drifting integral |W| (7.6e-5 at 30 s, bilinear velocity estimate)


def test_sigma_and_projection_bound_the_drift():
    """30 s of the drift set-up. Measured (seed 0): integral |W| 2.1e-5 (first 3 s) ->
    1.05e-4 (second half), |W1|, |W2| ratios 9.9, 10.1; sigma = 0.1: ratios 1.21, 1.40,
    |W| <= 5e-7; projection (W_max = 3e-5, eps = 0.1) holds |W| at the bound.
    Thresholds: integral ratios > 5 and |W| > 2 W_max; sigma ratios <= 2;
    projection |W| <= W_max (1 + 1e-6)."""

    def weights(law: str, **extra) -> np.ndarray:
        ctrl = {"preset": "new_mrac", "law": law, "gains": DRIFT_GAINS, **extra}
        _, out = run(drift_cfg(ctrl, 30.0), seed=0, every=100)
        assert out.status == 0
        return out.traces["W"]

    w_int = weights("integral")
    w_sig = weights("sigma", sigma=0.1)
    w_proj = weights("projection", w_max=W_MAX, epsilon=0.1)
    ratio = lambda w: _max_abs(w, 0.5, 1.0)[:2] / _max_abs(w, 0.0, 0.1)[:2]  # noqa: E731
    norm = lambda w: np.linalg.norm(w, axis=1)  # noqa: E731
    assert (ratio(w_int) > 5).all(), ratio(w_int)
    assert norm(w_int).max() > 2 * W_MAX  # the projection has something to do
    assert (ratio(w_sig) <= 2).all(), ratio(w_sig)
    assert norm(w_sig).max() < norm(w_int).max() / 10
    assert norm(w_proj).max() <= W_MAX * (1 + 1e-6), norm(w_proj).max()
    assert norm(w_proj).max() > 0.9 * W_MAX  # it is the bound that holds it, not luck


# 6. validation


def _validate(controller: dict) -> None:
    ExperimentConfig.model_validate(
        {
            "duration_s": 0.1,
            "controllers": [controller],
            "reference": {"kind": "constant", "value_m": 0.0},
        }
    )


@pytest.mark.parametrize(
    "controller,match",
    [
        ({"preset": "new_mrac", "gains": [1.0, 2.0]}, r"gains: 2 values for 5 features"),
        (
            {"preset": "old_mrac", "features": ["x1", "x2"]},
            r"gains: 3 values for 2 features",
        ),
        ({"preset": "dfmrac", "omega": [0.8, 0.8, 1.0, 0.8, 0.8]}, r"less than 1"),
        ({"preset": "dfmrac", "omega": [0.8] * 4}, r"omega: 4 values for 5 features"),
        ({"preset": "new_mrac", "gains": [10, 10, -1e6, 1e2, 1e2]}, r"greater than 0"),
        ({"preset": "new_mrac", "gains": [10, 10, 0.0, 1e2, 1e2]}, r"greater than 0"),
        ({"preset": "new_mrac", "features": ["x1", "x3"], "gains": [1, 1]}, r"x3|x1_sq"),
        ({"preset": "fancy_mrac"}, r"pi_sfc"),
        ({"preset": "new_mrac", "law": "leaky"}, r"derivative_free"),
        ({"preset": "dfmrac", "delay_samples": 0}, r"greater than or equal to 1"),
        ({"preset": "new_mrac", "initial_weights": [0.0]}, r"initial_weights: 1 values"),
    ],
    ids=[
        "gains_short",
        "features_without_gains",
        "omega_one",
        "omega_short",
        "negative_gain",
        "zero_gain",
        "unknown_feature",
        "unknown_preset",
        "unknown_law",
        "zero_delay",
        "initial_weights_short",
    ],
)
def test_invalid_controllers_are_rejected(controller, match):
    with pytest.raises(ValidationError, match=match):
        _validate(controller)


def test_unknown_feature_message_lists_the_valid_ones():
    with pytest.raises(ValidationError) as info:
        _validate({"preset": "new_mrac", "features": ["x1", "speed"], "gains": [1.0, 1.0]})
    msg = str(info.value)
    assert "speed" in msg
    for name in FEATURES:
        assert f"'{name}'" in msg, name


def test_valid_overrides_are_accepted():
    _validate({"preset": "dfmrac", "omega": [0.0] * 5, "delay_samples": 3, "gains": [1e-30] * 5})
    _validate({"preset": "old_mrac", "features": ["one"], "gains": [1.0]})
