"""The observer-based reference model of output-feedback (D)FMRAC (control/observer.py).

Riccati solution, error dynamics, discretisation, the error that drives the laws, the
initial state, the defaults, noise-free tracking against the state-feedback DFMRAC, and bad
parameters as config errors.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import observer as O
from npmdm_cli.control.design import DesignError
from npmdm_cli.control.laws import options as CO
from npmdm_cli.study import simulation as S
from npmdm_cli.study.designs import make_design

TS = 1e-4
TABLE2 = {
    "duration_s": 4.0,
    "metrics": {"window_s": [0.0, None]},
    "plant": {"parameters": "table10"},
    "design": {"parameters": "table1"},
    "dob": {"kind": "none"},
    "sensor": {"noise_std_m": 0.0},
    "controllers": ["dfmrac", "of_dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.7957747154594768},
}


@pytest.fixture(scope="module")
def design():
    return make_design(ExperimentConfig(**TABLE2))


def _riccati_residual(a, b, c, v, q0, r0, p):
    q_v = q0 + (v + 1) / v * np.outer(b, b)
    r_v = v / (v + 1) * r0
    return p @ a.T + a @ p - p @ c.T @ np.linalg.inv(r_v) @ c @ p + q_v, np.abs(q_v).max()


@pytest.mark.parametrize("v", [0.05, 0.5, 5.0])
def test_riccati_solution_is_spd_and_solves_the_equation(design, v):
    q0, r0 = np.diag(CO.DEFAULT_Q0), np.diag(CO.DEFAULT_R0)
    p, lv = O.riccati_gain(design.A_tilde, design.B_tilde, O.C_OUT, v, q0, r0)
    assert np.array_equal(p, p.T)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    res, scale = _riccati_residual(design.A_tilde, design.B_tilde, O.C_OUT, v, q0, r0, p)
    assert np.abs(res).max() < 1e-6 * scale
    np.testing.assert_allclose(lv, p @ O.C_OUT.T @ np.linalg.inv(v / (v + 1) * r0))


@pytest.mark.parametrize("feedback", ["estimate", "measured"])
@pytest.mark.parametrize("v", [0.05, 0.5, 5.0])
def test_error_dynamics_are_hurwitz_and_schur(design, v, feedback):
    od = O.design_observer(design, TS, True, v, CO.DEFAULT_Q0, CO.DEFAULT_R0, feedback)
    assert np.all(od.poles.real < 0)
    # the sampled error dynamics and the kernel's observer matrix: inside the unit circle
    assert np.abs(np.linalg.eigvals(expm(od.A_err * TS))).max() < 1.0
    assert np.abs(np.linalg.eigvals(od.ad)).max() < 1.0


def test_smaller_v_gives_a_faster_observer(design):
    """The LTR knob: (v + 1)/v grows as v falls, and so does the observer bandwidth."""
    speed = [
        np.abs(O.design_observer(design, TS, True, v, CO.DEFAULT_Q0, CO.DEFAULT_R0).poles).min()
        for v in (5.0, 0.5, 0.05)
    ]
    assert speed[0] < speed[1] < speed[2]


def test_default_poles_as_documented(design):
    od = O.design_observer(design, TS)
    mags = np.sort(np.abs(od.poles))
    np.testing.assert_allclose(mags, [1.058e3, 1.058e3, 1.732e3], rtol=2e-3)
    assert mags.min() > 4 * np.abs(design.poles).max()  # faster than the reference model


def test_q0_r0_act_only_relative_to_the_input_direction(design):
    """alpha Q_0, alpha R_0 give the gain of Q_0, R_0 with B~ / sqrt(alpha) (the docstring)."""
    q0, r0, alpha = np.diag(CO.DEFAULT_Q0), np.diag(CO.DEFAULT_R0), 1e4
    a, b = design.A_tilde, design.B_tilde
    _, l_scaled = O.riccati_gain(a, b, O.C_OUT, 0.5, alpha * q0, alpha * r0)
    _, l_b = O.riccati_gain(a, b / np.sqrt(alpha), O.C_OUT, 0.5, q0, r0)
    # The ARE solution is accurate relative to the gain's norm, not element by element: its
    # small off-diagonal entries (~1e-5 of the norm) moved by 1e-4 relative with scipy 1.17
    # (6e-6 with the scipy of 2026-12-16), the whole gain by 1e-7 of its norm.
    err = np.linalg.norm(l_scaled - l_b) / np.linalg.norm(l_b)
    assert err < 1e-6, err


def test_the_x_i_weight_gives_the_observer_integral_its_own_pole(design):
    slow = O.design_observer(design, TS, q0=(0.0, 0.0, 0.0))
    assert np.abs(slow.poles).min() < 10.0  # x^_3 barely corrected
    assert np.abs(O.design_observer(design, TS).poles).min() > 1e3


def test_config_and_control_defaults_agree():
    assert (CO.DEFAULT_V, CO.DEFAULT_Q0, CO.DEFAULT_R0, CO.DEFAULT_FEEDBACK) == (
        O.DEFAULT_V,
        O.DEFAULT_Q0,
        O.DEFAULT_R0,
        O.DEFAULT_FEEDBACK,
    )
    assert CO.ObserverConfig().v == O.DEFAULT_V
    assert CO.ObserverConfig().feedback == O.DEFAULT_FEEDBACK
    assert set(O.OBSERVER_KINDS) == {"none", "estimate", "measured"}


def _continuous_observer(design, od, feedback):
    """``x^' = A~ x^ + B~ u_n + R~ r + L_v (y_o - C x^)`` with u_n on x^ or on [y, x^_2, x_I]."""
    a, b, k = design.A_tilde, design.B_tilde, design.k_tilde
    kf = np.zeros((3, 3))
    kf[:, 0] = design.R_tilde
    kf += np.outer(b, design.K_f_tilde)
    if feedback == "estimate":
        return a - np.outer(b, k) - od.L_v @ O.C_OUT, np.hstack([kf, od.L_v])
    a_o = a - np.outer(b, [0.0, k[1], 0.0]) - od.L_v @ O.C_OUT
    return a_o, np.hstack([kf, od.L_v - np.outer(b, [k[0], k[2]])])


@pytest.mark.parametrize("feedback", ["estimate", "measured"])
def test_discretisation_is_the_exact_zoh(design, feedback):
    od = O.design_observer(design, TS, feedback=feedback)
    a, b = _continuous_observer(design, od, feedback)
    blk = np.zeros((8, 8))
    blk[:3, :3], blk[:3, 3:] = a, b
    e = expm(blk * TS)
    np.testing.assert_allclose(od.ad, e[:3, :3], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.hstack([od.br, od.by]), e[:3, 3:], rtol=1e-9, atol=1e-15)


def test_error_weights_are_the_measured_part_of_pb(design):
    od = O.design_observer(design, TS)
    pb = design.PB
    np.testing.assert_array_equal(od.g, [pb[0], pb[2]])
    dropped = abs(pb[1]) / np.linalg.norm(pb)
    assert 0.005 < dropped < 0.015  # "1.0 % of P B~ by norm" (the docstring)


def test_bad_parameters_raise_design_errors(design):
    with pytest.raises(DesignError, match="v must be > 0"):
        O.design_observer(design, TS, v=0.0)
    with pytest.raises(DesignError, match="R_0"):
        O.design_observer(design, TS, r0=(1e-10, 0.0))
    with pytest.raises(DesignError, match="Q_0"):
        O.design_observer(design, TS, q0=(-1.0, 0.0, 0.0))
    with pytest.raises(DesignError, match="3x3"):
        O.design_observer(design, TS, q0=(1.0, 0.0))
    with pytest.raises(DesignError, match="feedback"):
        O.design_observer(design, TS, feedback="both")


@pytest.fixture(scope="module")
def table2_runs():
    cfg = ExperimentConfig(**TABLE2)
    out = {}
    for ctrl in cfg.controllers:
        inputs = S.prepare(cfg, ctrl, 1)
        out[ctrl.label] = (inputs, S.run(inputs, trace_every=1))
    return out


def test_noise_free_tracking_matches_the_state_feedback_dfmrac(table2_runs):
    """Table 2 set-up (noise-free), 4 s. Measured: RMSE 0.044 nm (dfmrac) and 0.066 nm
    (of_dfmrac; 0.067 nm with feedback estimate), max 0.69 and 0.82 nm, both in the start
    transient (at 4.8 and 8.2 ms); after the first second 0.030 and 0.045 nm. Tolerance: |delta RMSE| <= 0.05 nm and |delta max| <= 0.5 nm,
    0.05 % and 0.5 % of the 100 nm amplitude: the two loops differ by the observer's
    predictor lag (x^[k] from y up to k - 1) and its 1e3 rad/s poles, which shape only
    the first ~10 ms."""
    sf, of = (table2_runs[k][1] for k in ("dfmrac", "of_dfmrac"))
    assert sf.status == of.status == 0
    rmse = [np.sqrt(np.mean(o.e**2)) for o in (sf, of)]
    emax = [np.abs(o.e).max() for o in (sf, of)]
    assert abs(rmse[1] - rmse[0]) <= 0.05e-9
    assert abs(emax[1] - emax[0]) <= 0.5e-9
    late = slice(len(sf.e) // 4, None)  # after the first second: the same steady tracking
    assert np.sqrt(np.mean(of.e[late] ** 2)) <= np.sqrt(np.mean(sf.e[late] ** 2)) + 0.02e-9
    assert np.abs(of.traces["u_ad"]).max() > 0  # the adaptive path ran


def test_the_output_error_drives_the_law_and_the_observer_starts_at_rest(table2_runs):
    x0 = {"parameters": "table10", "initial_state": [2e-8, 0.0]}
    cfg = ExperimentConfig(**{**TABLE2, "duration_s": 0.05, "plant": x0})
    inputs = S.prepare(cfg, cfg.controllers[1], 1)
    tr = S.run(inputs, trace_every=1).traces
    pb = inputs.design.PB
    # x^ is in the x_m columns and v_hat is x^_2: s has no velocity term
    np.testing.assert_array_equal(tr["v_hat"], tr["x_m2"])
    s = (tr["y"] - tr["x_m1"]) * pb[0] + (tr["x_i"] - tr["x_m3"]) * pb[2]
    np.testing.assert_allclose(tr["s"], s, rtol=1e-12, atol=1e-300)
    assert (tr["x_m1"][0], tr["x_m2"][0], tr["x_m3"][0]) == (2e-8, 0.0, 0.0)
    assert int(table2_runs["dfmrac"][0].kernel.run["observer"]) == O.OBSERVER_NONE
    assert int(inputs.kernel.run["observer"]) == O.OBSERVER_VELOCITY  # feedback: measured


def test_observer_kind_none_turns_a_preset_off():
    cfg = ExperimentConfig(
        **{**TABLE2, "controllers": [{"preset": "of_dfmrac", "observer": {"kind": "none"}}]}
    )
    assert cfg.controllers[0].observer_settings() is None
    assert S.prepare(cfg, cfg.controllers[0], 1).observer is None


BAD = [
    ("{v: 0}", "v"),
    ("{v: -1.0}", "v"),
    ("{r0: [0.0, 1.0e-10]}", "r0"),
    ("{q0: [-1.0, 0.0, 0.0]}", "q0"),
    ("{q0: [0.0, 0.0]}", "q0"),
    ("{kind: kalman}", "kind"),
    ("{feedback: both}", "feedback"),
    ("{gain: 3}", "gain"),
]


@pytest.mark.parametrize(("obs", "key"), BAD, ids=[b[0] for b in BAD])
def test_bad_observer_parameters_are_config_errors(tmp_path, obs, key):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(
        "name: bad\nduration_s: 0.01\n"
        f"controllers: [{{preset: of_dfmrac, observer: {obs}}}]\n"
        "reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 1.0}\n"
    )
    res = CliRunner().invoke(app, ["run", str(cfg), "--dry-run"])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert "bad.yaml" in lines[0] and key in lines[0] and "Traceback" not in res.output
