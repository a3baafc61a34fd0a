"""The cases of a tuning (scenarios on models, ensembles as their members) and how one
point's runs become the objective with its constraint penalties."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.tuning.evaluator import TuneEvaluator, make_cases
from npmdm_cli.tuning.paths import load_tuning


def test_an_ensemble_is_its_members_with_their_keys_applied(workdir, tuning_yaml):
    (workdir / "t.yaml").write_text(tuning_yaml(models="[nominal, machine_ensemble]"))
    cfg, _ = load_tuning(workdir / "t.yaml")
    cases = make_cases(cfg, workdir / "t.yaml")
    train = [c for c in cases if c.group == "training"]
    assert [c.model for c in train] == ["nominal", "machine", "machine_h3"]
    assert train[0].raw["sensor"]["noise_std_m"] == 1.0e-9  # the catalogue's
    assert train[1].raw["sensor"]["noise_std_m"] != 1.0e-9  # the machine model's
    assert all(c.raw["duration_s"] == 2.0 for c in train)  # the scenario's set
    assert [c.label for c in cases if c.group == "held_out"] == ["table16_17_double_steps[0]"]


def _rows(model: str, sat: float, rmse: float = 10.0, status: str = "ok") -> list[dict]:
    return [{"group": "training", "scenario": "s", "model": model, "row": 0, "weight": 1.0,
             "status": status, "rmse_nm": rmse, "max_error_nm": 10 * rmse,
             "saturation_fraction": sat, "w_norm_max": np.nan}]  # fmt: skip


def _fake(workdir, tuning_yaml, constraints: str, aggregate: str = "mean"):
    text = tuning_yaml(constraints=constraints) + f"objective: {{aggregate: {aggregate}}}\n"
    (workdir / "t.yaml").write_text(text)
    cfg, _ = load_tuning(workdir / "t.yaml")
    fake = SimpleNamespace(cfg=cfg, baseline_w_norm=None, margins_penalties=lambda v: {})
    return fake


def test_saturation_is_a_per_model_penalty_then_aggregated(workdir, tuning_yaml):
    fake = _fake(workdir, tuning_yaml, "{max_saturation_fraction: 0.1, positive_definite: false}",
                 aggregate="worst")  # fmt: skip
    rows = pd.DataFrame(_rows("a", 0.0, rmse=10.0) + _rows("b", 0.2, rmse=10.0))
    j, res, scores, pens = TuneEvaluator.score(fake, rows, None)
    # log10 10 = 1 and log10 100 = 2: J_m = 1.5; b saturates 0.2 > 0.1: 1 * (1 + 1) = 2
    assert scores == pytest.approx({"a": 1.5, "b": 3.5})
    assert pens == {"saturation@a": 0.0, "saturation@b": 2.0}
    assert j == pytest.approx(3.5) and res @ res == pytest.approx(3.5 + 3.0)


def test_a_failed_run_counts_as_the_penalty(workdir, tuning_yaml):
    fake = _fake(workdir, tuning_yaml, "{positive_definite: false}")
    rows = pd.DataFrame(_rows("a", 0.0, status="diverged"))
    j, *_ = TuneEvaluator.score(fake, rows, None)
    assert j == pytest.approx(6.0)


def test_weight_growth_against_the_baseline(workdir, tuning_yaml):
    fake = _fake(workdir, tuning_yaml, "{weight_growth: {config: weight_drift, max_ratio: 2.0}}")
    fake.baseline_w_norm = 4.0
    drift = pd.DataFrame([{"group": "drift", "w_norm_max": 12.0}])
    # 12 / 4 = 3 > 2: 1 * (1 + 0.5)
    assert TuneEvaluator.growth_penalty(fake, drift) == pytest.approx(1.5)
    drift["w_norm_max"] = 7.9
    assert TuneEvaluator.growth_penalty(fake, drift) == 0.0


def test_an_index_into_a_default_vector_sets_one_entry(workdir, tuning_yaml):
    """``design.q_lqr.2`` on scenarios that leave q_lqr to its default (Table 11): the
    vector is written out first, so the index sets the integrator weight alone."""
    extra = "\n  design.q_lqr.2: {bounds: [1.0e12, 1.0e14], scale: log}"
    (workdir / "t.yaml").write_text(tuning_yaml(parameters=extra))
    cfg, _ = load_tuning(workdir / "t.yaml")
    ev = TuneEvaluator(cfg, workdir / "t.yaml", workdir / "scratch")
    (runs,) = [r for r in ev.runs_at({"design.q_lqr.2": 2.0e13}, ("training",)) if r]
    assert runs[0].scenario.design.q_lqr == (1e8, 1e3, 2.0e13)
    (base,) = [r for r in ev.runs_at(None, ("training",)) if r]
    assert base[0].scenario.design.q_lqr == (1e8, 1e3, 4e13)


def test_an_experiment_bound_the_schema_refuses_is_one_line(workdir, tuning_yaml):
    extra = "\n  design.r_lqr: {bounds: [-1.0, 10.0]}"
    (workdir / "t.yaml").write_text(tuning_yaml(parameters=extra))
    cfg, _ = load_tuning(workdir / "t.yaml")
    with pytest.raises(ConfigError) as info:
        TuneEvaluator(cfg, workdir / "t.yaml", workdir / "scratch")
    (line,) = info.value.problems
    assert "parameters.design.r_lqr: bound -1" in line and "\n" not in line


def test_the_overlay_writes_a_tuned_entry_as_its_whole_vector():
    from npmdm_cli.tuning.session import _whole_vectors

    same = [SimpleNamespace(raw={"design": {"q_lqr": [1e8, 1e3, 4e13]}}) for _ in range(2)]
    ev = SimpleNamespace(cases=same)
    values = {"design.q_lqr.0": 5e8, "design.q_lqr.2": 1e15, "dob.cutoff_rad_s": 2e3}
    assert _whole_vectors(values, ev) == {
        "design.q_lqr": [5e8, 1e3, 1e15],
        "dob.cutoff_rad_s": 2e3,
    }
    differ = [*same, SimpleNamespace(raw={"design": {"q_lqr": [1e9, 1e3, 4e13]}})]
    kept = _whole_vectors(values, SimpleNamespace(cases=differ))
    assert kept == values  # the scenarios' vectors differ: each entry stays indexed


def test_the_same_scenario_under_two_sets_is_labelled_apart(workdir, tuning_yaml):
    text = tuning_yaml().replace(
        "held_out:\n",
        "held_out:\n  - {config: table16_17_double_steps, rows: [0], set: {duration_s: 2.0}}\n",
    )
    (workdir / "t.yaml").write_text(text)
    cfg, _ = load_tuning(workdir / "t.yaml")
    held = [c.label for c in make_cases(cfg, workdir / "t.yaml") if c.group == "held_out"]
    assert held == [
        "table16_17_double_steps[0] (duration_s=2.0)",
        "table16_17_double_steps[0] (duration_s=3.0)",
    ]
