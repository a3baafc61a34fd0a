"""A user's mistake in a tuning config is one line and exit 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app

CASES = {
    "unknown controller path": (
        {"parameters": "\n  omgea.2: {bounds: [0.5, 0.9]}"},
        "parameters.omgea.2: unknown key 'omgea' in the top level (did you mean 'omega'?)",
    ),
    "unknown design path": (
        {"parameters": "\n  design.q_lqrr: {bounds: [1.0, 10.0]}"},
        "did you mean 'q_lqr'",
    ),
    "empty bounds": (
        {"parameters": "\n  omega.2: {bounds: [0.8, 0.8]}"},
        "must be < high",
    ),
    "log of non-positive": (
        {"parameters": "\n  omega.2: {bounds: [0.0, 0.9], scale: log}"},
        "a log scale needs positive bounds",
    ),
    "bound the controller refuses": (
        {"parameters": "\n  omega.2: {bounds: [0.5, 1.5]}"},
        "parameters.omega.2: bound 1.5",
    ),
    "constraint on an unknown metric": (
        {"constraints": "{max_saturaton_fraction: 0.1}"},
        "did you mean 'max_saturation_fraction'",
    ),
    "anti-windup gain without back-calculation": (
        {"parameters": "\n  anti_windup.gain: {bounds: [0.1, 1.9]}"},
        "anti_windup.kind is none, where the gain has no effect",
    ),
    "unknown anti-windup key": (
        {"parameters": "\n  anti_windup.gian: {bounds: [0.1, 1.9]}"},
        "unknown key 'gian' in anti_windup (did you mean 'gain'?)",
    ),
    "a lag in the state-feedback loop": (
        {"constraints": "{margins: {phase_deg: 30.0, lag_s: 4.1e-4}}"},
        "lag_s: only the loop 'kernel' has an actuator lag (give loop: kernel)",
    ),
    "unknown margins loop": (
        {"constraints": "{margins: {loop: kernal}}"},
        "constraints.margins.loop",
    ),
    "unknown model": ({"models": "[machin]"}, "did you mean 'machine'"),
    "unknown scenario config": (
        {"models": "[nominal]", "parameters": ""},
        "training.0.config: sine_swep: no such experiment config; did you mean 'sine_sweep'?",
    ),
}


def run_cli(workdir: Path, text: str):
    (workdir / "bad.yaml").write_text(text)
    return CliRunner().invoke(app, ["tune", str(workdir / "bad.yaml"), "--results",
                                    str(workdir / "results")])  # fmt: skip


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_tuning_config(workdir, tuning_yaml, case):
    over, message = CASES[case]
    text = tuning_yaml(**over)
    if case == "unknown scenario config":
        text = text.replace("config: sine_sweep", "config: sine_swep")
    res = run_cli(workdir, text)
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.splitlines() if x.strip()]
    assert len(lines) == 1, res.output
    assert message in lines[0], lines[0]
    assert "Traceback" not in res.output


def test_held_out_must_be_unseen(workdir, tuning_yaml):
    text = tuning_yaml().replace("table16_17_double_steps, rows: [0], set: {duration_s: 3.0}",
                                 "sine_sweep, rows: [5]")  # fmt: skip
    res = run_cli(workdir, text)
    assert res.exit_code == 2, res.output
    assert "held-out scenarios must be unseen" in res.output


def test_a_set_the_experiment_refuses(workdir, tuning_yaml):
    res = run_cli(workdir, tuning_yaml().replace("{duration_s: 2.0}", "{duration: 2.0}"))
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.splitlines() if x.strip()]
    assert len(lines) == 1 and "training sine_sweep[5] on nominal" in lines[0]
    assert "duration: unknown key" in lines[0]


def test_rows_beyond_the_sweep(workdir, tuning_yaml):
    res = run_cli(workdir, tuning_yaml().replace("rows: [5]", "rows: [99]"))
    assert res.exit_code == 2, res.output
    assert "rows [99]: the sweep has 11 points" in res.output


def test_anti_windup_gain_is_tunable_with_back_calculation(workdir, tuning_yaml):
    from npmdm_cli.tuning.paths import load_tuning, tuned_controller, validate_controller

    text = tuning_yaml(parameters="\n  anti_windup.gain: {bounds: [0.1, 1.9]}").replace(
        "controller: dfmrac", "controller: {preset: dfmrac, anti_windup: {kind: back_calculation}}"
    )
    (workdir / "aw.yaml").write_text(text)
    cfg, _ = load_tuning(workdir / "aw.yaml")
    base = {"preset": "dfmrac", "anti_windup": {"kind": "back_calculation"}}
    ctrl = tuned_controller(base, {"anti_windup.gain": 0.4})
    assert ctrl["anti_windup"] == {"kind": "back_calculation", "gain": 0.4}
    assert validate_controller(ctrl) is None
    assert validate_controller(tuned_controller(base, {"anti_windup.gain": 2.5})) is not None
