"""The integral MRAC on a linear plant with a constant matched uncertainty, Eq. (37)-(62).

Chapter 2 of the thesis: with the matched uncertainty exactly ``W_true^T [x1, x2, 1]``
(Eq. 39) the Lyapunov function of Eq. (55) does not rise (up to the discretisation) and the
weights converge to ``W_true`` under persistent excitation. Numbers quoted in the comments
were measured with Ts = 1e-4 s on this kernel.

Reference model and sampling
----------------------------
The controlled plant is a *sampled-data* loop (``u`` held over a sample, ``x_I`` by forward
Euler). A reference model that discretises the continuous ``A_m`` of Eq. (41/66) is not that
loop: with the exact compensation ``W = W_true`` the error ``x~ - x_m`` equals the model's
half-sample lag ``~ r_dot Ts / 2`` (3.2e-8 m for a 10 um, 10 Hz sine), and the adaptive law
"adapts" to it (weights ``[+73.2, +0.377]`` instead of ``[-7.29, -0.666]``, V of Eq. (55) rising
9.5-fold; found by this file). The package therefore uses the sampled-data nominal loop
(``design.reference_model: sampled``, the default); this file checks it against the nominal
plant integrated by ``solve_ivp`` under the sampled control of Eq. (31), and checks that the
``continuous`` option still shows the documented lag.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models.plant_setup import P_FORCE, state_space
from npmdm_cli.study import simulation

TS = 1e-4


def run(cfg: ExperimentConfig, seed: int = 0, every: int = 1):
    inputs = simulation.prepare(cfg, cfg.controllers[0], seed)
    return inputs, simulation.run(inputs, trace_every=every)


# The linear, exactly-known matched uncertainty of Eq. (37)-(39).
# True plant: Table 1 with a stiffer spring and more damping (and optionally a constant force);
# design model: Table 1. m, k_m, k_r are the nominal ones, friction is zero, so the matched
# uncertainty is exactly W_true^T [x1, x2, 1] with the Eq. (39) weights.
C_TRUE, D_TRUE = 350.0, 15.0
A_REF, F_REF = 1e-5, 10.0  # 10 um sine at 10 Hz (no offset: x1 has no constant part)


def linear_cfg(
    features: tuple[str, ...],
    rates: tuple[float, ...],
    force_N: float = 0.0,
    duration_s: float = 3.0,
    ts: float = TS,
) -> ExperimentConfig:
    """Exact state (true velocity, no noise, no DOB). ``Gamma_i = rate_i / <phi_i^2>``.

    ``s`` is tiny (the error is in metres, ``|P B~| ~ 0.6``) and ``phi`` is too (x1 ~ 1e-5 m), so
    the gains are huge: Gamma = [6e17, 5.1e12, 1e6] for [x1, x2, one]. Larger rates break the
    discrete loop (x1 at 1e8 makes V rise by 0.67 V0; one at 1e9 diverges).
    """
    omega = 2 * math.pi * F_REF
    mean_sq = {"x1": A_REF**2 / 2, "x2": (A_REF * omega) ** 2 / 2, "one": 1.0}
    gains = [r / mean_sq[f] for f, r in zip(features, rates, strict=True)]
    return ExperimentConfig(
        duration_s=duration_s,
        sample_time_s=ts,
        plant={
            "parameters": "table1",
            "stiffness_N_per_m": C_TRUE,
            "damping_N_s_per_m": D_TRUE,
            "friction": {"coulomb_N": 0.0, "static_N": 0.0, "viscous_N_s_per_m": 0.0},
            "external_force_N": force_N,
        },
        design={"parameters": "table1"},
        estimator={"velocity": "true"},
        sensor={"noise_std_m": 0.0},
        dob={"kind": "none"},
        controllers=[{"preset": "old_mrac", "features": list(features), "gains": gains}],
        reference={"kind": "sine", "amplitude_m": A_REF, "frequency_hz": F_REF},
        metrics={"position": "true"},
    )


def w_true_eq39(inputs: simulation.KernelInputs, features: tuple[str, ...]) -> np.ndarray:
    """Eq. (39): W_s = [m/(km kr) (-dc/m), m/(km kr) (-dd/m), F_ext/(km kr)] (nominal m, km, kr)."""
    t, n = inputs.true_plant, inputs.nominal
    assert (t.mass_kg, t.motor_constant_N_per_A, t.resistance_coefficient) == (
        n.mass_kg,
        n.motor_constant_N_per_A,
        n.resistance_coefficient,
    )
    g = n.motor_constant_N_per_A * n.resistance_coefficient
    m = n.mass_kg
    dc = t.stiffness_N_per_m - n.stiffness_N_per_m
    dd = t.damping_N_s_per_m - n.damping_N_s_per_m
    force = inputs.kernel.plant.pp[P_FORCE]
    ws = {"x1": m / g * (-dc / m), "x2": m / g * (-dd / m), "one": force / g}
    return np.array([ws[f] for f in features])


def lyapunov(inputs, out, w_true: np.ndarray) -> np.ndarray:
    """Eq. (55): V = e^T P e + W~^T Gamma^-1 W~, e = x~ - x_m, x~ = [y, x2, x_I], W~ = W - W^."""
    tr = out.traces
    e = np.column_stack([tr["y"] - tr["x_m1"], tr["x2"] - tr["x_m2"], tr["x_i"] - tr["x_m3"]])
    w_err = w_true - tr["W"]
    p = inputs.design.P
    gamma = inputs.kernel.law.gain
    return np.einsum("ki,ij,kj->k", e, p, e) + np.sum(w_err**2 / gamma, axis=1)


def rise_above_running_min(v: np.ndarray) -> float:
    """Largest ``V[k] - min_{j<=k} V[j]``: 0 for a non-increasing sequence."""
    return float(np.max(v - np.minimum.accumulate(v)))


def zoh_corrected_weights(w_true: np.ndarray) -> np.ndarray:
    """The weights the sampled loop converges to for ``[x1, x2]`` on a sine of frequency w.

    ``u_ad`` is held over the sample while ``Delta(x(t))`` is not; matching its average over
    the sample, ``x1 + Ts/2 x2`` and ``x2 - Ts/2 w^2 x1`` (a sine), gives to first order in Ts
    ``W1* = W1 - W2 Ts w^2 / 2`` and ``W2* = W2 + W1 Ts / 2`` (1.8 % and 0.05 % off W_true).
    """
    w = 2 * math.pi * F_REF
    return np.array([w_true[0] - w_true[1] * TS * w * w / 2, w_true[1] + w_true[0] * TS / 2])


LYAP_CASES = {
    # stiffness/damping mismatch, features [x1, x2]
    "stiffness_damping": (("x1", "x2"), (3e7, 1e6), 0.0),
    # plus a constant force of 0.05 N and the constant feature
    "with_external_force": (("x1", "x2", "one"), (3e7, 1e6, 1e6), 0.05),
}


@pytest.mark.parametrize("case", list(LYAP_CASES))
def test_lyapunov_function_does_not_rise(case):
    """Eq. (55)-(59): V' = -|e|^2 <= 0. Sampled, V may rise by the discretisation error only.

    Measured ``max_k (V[k] - min_{j<=k} V[j]) / V[0]`` = 2.9e-3 / 1.1e-3 at Ts = 1e-4 (at the
    start of the run, t ~ 14 ms) and 8.7e-4 / 3.5e-4 at Ts/2: it shrinks ~Ts^1.7, i.e. it is the
    discretisation. Tolerance: 5e-3 V[0] at Ts, and at least a 2x reduction at Ts/2.
    """
    features, rates, force = LYAP_CASES[case]
    rises = []
    for ts, duration in ((TS, 3.0), (TS / 2, 0.5)):
        inputs, out = run(linear_cfg(features, rates, force, duration, ts))
        assert out.status == 0
        tr = out.traces
        np.testing.assert_array_equal(tr["y"], tr["x1"])  # no noise: x~_1 = y = x1
        w_true = w_true_eq39(inputs, features)
        # the package's ideal matched uncertainty (Eq. 45) is the Eq. (39) weights times phi
        np.testing.assert_allclose(tr["delta_ideal"], tr["phi"] @ w_true, rtol=1e-9, atol=1e-15)
        v = lyapunov(inputs, out, w_true)
        rises.append(rise_above_running_min(v) / v[0])
        if ts == TS:
            assert rises[0] < 5e-3, rises[0]
            # V does go down: 6.8e-7 V0 for [x1, x2]; 0.77 V0 with the constant feature,
            # whose weight stalls (see test_constant_feature_weight_stalls)
            assert v[-1] < (1e-5 if force == 0 else 0.8) * v[0]
    assert rises[1] < rises[0] / 2, rises


def test_weights_converge_to_eq39():
    """Persistent excitation (one sine, two weights): W^ -> W_true of Eq. (39).

    Measured at 4 s: W^ = [-7.15533, -0.666109] against W_true = [-7.28571, -0.665714]
    (1.8 % and 0.06 %); the difference is the held u_ad (zoh_corrected_weights: W* =
    [-7.15431, -0.666079], matched to 1.4e-4 and 4.5e-5). Tolerances: 3 % (x1), 0.2 % (x2) on
    W_true and 1e-3 on W*. At 1 s W1 is still 11 % off and over the last second it moves by
    1.2e-5 relative (tolerance 1e-4), so convergence is what is tested.
    """
    features = ("x1", "x2")
    inputs, out = run(linear_cfg(features, (3e7, 1e6), duration_s=4.0))
    assert out.status == 0
    w_true = w_true_eq39(inputs, features)
    np.testing.assert_allclose(w_true, [-51 / 7, -4.66 / 7])
    w = out.traces["W"]
    w_end = w[-1]
    np.testing.assert_allclose(w_end, zoh_corrected_weights(w_true), rtol=1e-3)
    assert abs(w_end[0] / w_true[0] - 1) < 0.03
    assert abs(w_end[1] / w_true[1] - 1) < 2e-3
    # and it did converge: the last second is flat, the first was far off
    assert (np.ptp(w[-int(1 / TS) :], axis=0) < 1e-4 * np.abs(w_true)).all()
    assert abs(w[int(1 / TS), 0] / w_true[0] - 1) > 0.05


def test_constant_feature_weight_stalls():
    """The constant feature's weight does not converge in practice (a finding, not the thesis).

    The PI-SFC's integrator absorbs a constant W~_one (e_3 = W~_one / k~_3 with s ~ 0): the
    linearised error/weight system has an eigenvalue ~ -4e-7 1/s whatever Gamma. The fast
    transient leaves ``W~_one = W~_one(0) / (1 + Gamma P_33 / k~_3^2)`` (P_33 / k~_3^2 = 2.99e-7),
    0.7699 for Gamma = 1e6; measured 0.76992. Tolerance 1 %. The x1, x2 weights still converge
    (to 1 % of W* at 3 s).
    """
    features = ("x1", "x2", "one")
    inputs, out = run(linear_cfg(features, (3e7, 1e6, 1e6), 0.05))
    assert out.status == 0
    w_true = w_true_eq39(inputs, features)
    w_end = out.traces["W"][-1]
    d = inputs.design
    gamma_one = inputs.kernel.law.gain[2]
    predicted = 1.0 / (1.0 + gamma_one * d.P[2, 2] / d.k_tilde[2] ** 2)
    assert (w_true[2] - w_end[2]) / w_true[2] == pytest.approx(predicted, rel=0.01)
    # still converging at 3 s with the constant feature present: 3.4e-3 and 1.7e-4 off W*
    np.testing.assert_allclose(w_end[:2], zoh_corrected_weights(w_true[:2]), rtol=1e-2)


def test_package_reference_model_is_the_sampled_loop():
    """The package's default reference model steps the nominal plant as the kernel controls
    it. Built here otherwise than the package's block exponential: each sample integrated
    by ``solve_ivp`` (DOP853) with ``u`` of Eq. (31), ``-k~^T x~ + K~_f Y~``, held, and
    ``x_I`` (the integral of ``r - x1``) by forward Euler; random states and references."""
    cfg = linear_cfg(("x1", "x2"), (3e7, 1e6))
    inputs = simulation.prepare(cfg, cfg.controllers[0], 0)
    am, bm = inputs.kernel.model.am_d, inputs.kernel.model.bm_d
    ts = float(inputs.kernel.run["ts"])
    a, b, _, _ = state_space(inputs.nominal)
    d = inputs.design
    kf = d.K_f_tilde if inputs.kernel.run["feedforward"] else np.array([d.k_p, 0.0, 0.0])
    rng = np.random.default_rng(0)
    xm = np.array([1e-6, -2e-5, 3e-9])
    ref = xm.copy()
    for _ in range(20):
        y = rng.normal(size=3) * [1e-5, 1e-4, 1e-3]  # r, r_dot, r_ddot
        u = -d.k_tilde @ ref + kf @ y
        sol = solve_ivp(lambda t, x, u=u: a @ x + b.ravel() * u, (0.0, ts), ref[:2],
                        method="DOP853", rtol=1e-12, atol=1e-20)  # fmt: skip
        ref = np.array([*sol.y[:, -1], ref[2] + ts * (y[0] - ref[0])])
        xm = am @ xm + bm @ y
        np.testing.assert_allclose(xm, ref, rtol=1e-8, atol=1e-15)


def test_continuous_reference_model_option_shows_the_half_sample_lag():
    """``design.reference_model: continuous`` (ZOH of A_m) lags the sampled loop by ~Ts/2 and
    the law learns the lag: the weights end far from W_true (measured [+73.2, +0.377] against
    [-7.29, -0.666]); asserted as 'the x1 weight has the wrong sign'."""
    cfg = linear_cfg(("x1", "x2"), (3e7, 1e6))
    cfg = cfg.model_copy(
        update={"design": cfg.design.model_copy(update={"reference_model": "continuous"})}
    )
    inputs, out = run(cfg)
    w_true = w_true_eq39(inputs, ("x1", "x2"))
    assert np.sign(out.traces["W"][-1][0]) != np.sign(w_true[0])


def test_lyapunov_and_convergence_with_package_reference_model():
    features = ("x1", "x2")
    inputs, out = run(linear_cfg(features, (3e7, 1e6)))
    w_true = w_true_eq39(inputs, features)
    v = lyapunov(inputs, out, w_true)
    assert rise_above_running_min(v) / v[0] < 5e-3
    np.testing.assert_allclose(out.traces["W"][-1], w_true, rtol=0.03)
