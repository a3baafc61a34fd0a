"""Only experiments run as the catalogue gives them enter the verdict and the claims."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.judged import config_differences, not_judged
from npmdm_cli.report.pages import report_all
from npmdm_cli.study.experiment import resolved_config
from npmdm_cli.thesis.runs import catalogue_dir

CONTROLLERS = ["old_mrac", "new_mrac", "dfmrac"]


def _resolved(**changes) -> dict:
    raw, _ = load_yaml(catalogue_dir() / "table02_sine_sim.yaml")
    raw.update(changes)
    return resolved_config(ExperimentConfig.model_validate(raw))  # as `run` records it


def _table02(root: Path, folder: str, rmse_nm: float, **manifest) -> Path:
    """A synthetic Table 2 experiment: max error 0.975 nm as published, RMSE as given."""
    d = root / folder
    d.mkdir(parents=True)
    rows = []
    for c in CONTROLLERS:
        row = {"run_key": f"{folder}-{c}", "controller": c, "preset": c, "status": "ok"}
        row["reason"] = ""
        row.update(dict.fromkeys(METRIC_COLUMNS, math.nan))
        row.update(rmse_nm=rmse_nm, max_error_nm=0.975)
        rows.append(row)
    pd.DataFrame(rows).to_csv(d / "runs.csv", index=False)
    base = {"experiment": "table02_sine_sim", "table": "2", "sweep_keys": []}
    base.update(controllers=CONTROLLERS, overrides=[], resolved_config=_resolved())
    base.update(manifest)
    (d / "manifest.json").write_text(json.dumps(base))
    return d


def test_overrides_model_and_config_are_not_judged(tmp_path):
    cat = catalogue_dir()
    base = {"experiment": "table02_sine_sim", "overrides": [], "resolved_config": _resolved()}
    assert not_judged(base, cat) is None
    assert not_judged({**base, "overrides": ["duration_s=0.5"]}) == (
        "table02_sine_sim ran with --set duration_s=0.5"
    )
    assert "machine model m1" in not_judged({**base, "model": {"name": "m1"}})
    short = {**base, "resolved_config": _resolved(duration_s=0.5)}
    assert not_judged(short) is None  # nothing to compare without the catalogue
    assert "duration_s=0.5" in not_judged(short, cat)
    window = {**base, "resolved_config": _resolved(metrics={"window_s": [1.0, None]})}
    assert "metrics.window_s=[1.0, None]" in not_judged(window, cat)
    other = {**base, "experiment": "my_table02"}
    assert "not a catalogue experiment" in not_judged(other, cat)


def test_description_is_no_difference():
    ref = _resolved()
    assert config_differences({**ref, "description": "mine"}, ref) == []
    assert config_differences({**ref, "duration_s": 1.0}, ref) == ["duration_s=1.0"]


def test_report_leaves_an_overridden_run_out_of_the_verdict(tmp_path):
    _table02(tmp_path, "table02_sine_sim", rmse_nm=0.045 * 2.3, overrides=["duration_s=0.5"])
    report_all(tmp_path, catalogue=catalogue_dir())
    text = (tmp_path / "report.md").read_text()
    verdict = text.split("## Reproduction")[0]
    assert "not judged: table02_sine_sim ran with --set duration_s=0.5" in verdict
    assert "Not reproduced under" not in verdict
    assert "| 2 | rmse_nm |" not in verdict

    # the same run without overrides is judged (and, RMSE x2.3, not reproduced)
    nominal = tmp_path / "nominal"
    _table02(nominal, "table02_sine_sim", rmse_nm=0.045 * 2.3)
    report_all(nominal, catalogue=catalogue_dir())
    verdict = (nominal / "report.md").read_text().split("## Reproduction")[0]
    assert "Not reproduced under the nominal simulation: Tables 2" in verdict
    assert "not judged" not in verdict


def test_left_out_run_beside_a_judged_one(tmp_path):
    _table02(tmp_path, "table02_sine_sim", rmse_nm=0.045)
    _table02(tmp_path, "short", rmse_nm=0.045 * 2.3, resolved_config=_resolved(duration_s=0.5))
    report_all(tmp_path, catalogue=catalogue_dir())
    text = (tmp_path / "report.md").read_text()
    verdict = text.split("## Reproduction")[0]
    assert "Reproduced under the nominal simulation: Tables 2" in verdict
    assert "not judged: table02_sine_sim ran with a config that differs" in verdict
    assert "duration_s=0.5" in verdict
    assert "Not judged:" in text.split("## Experiments")[1]  # the experiment's own facts


def test_claim_on_a_left_out_experiment_is_not_judged(tmp_path):
    from npmdm_cli.published.evaluation import evaluate

    (tmp_path / "weight_drift").mkdir()
    (tmp_path / "weight_drift" / "runs.csv").write_text("run_key,controller,status\n")
    why = "weight_drift ran with --set duration_s=1"
    claims = evaluate(tmp_path, {"weight_drift": why})
    drift = claims[claims["claim"].str.contains("drift")].iloc[0]
    assert drift["note"] == f"not judged: {why}"
    assert pd.isna(drift["holds"])


def test_a_catalogue_experiment_as_run_records_it_is_judged(tmp_path):
    """Through `run` itself: its manifest against the catalogue's own config."""
    from npmdm_cli.study.experiment import build_runs, run_experiment

    path = catalogue_dir() / "table02_sine_sim.yaml"
    raw, base, runs, name = build_runs(path, None)
    short = [r for r in runs][:1]
    _, manifest = run_experiment(path, short, raw, base, name, tmp_path / "o", sets=[])
    assert not_judged(manifest, catalogue_dir()) is None
    raw2, base2, runs2, _ = build_runs(path, ["controllers.1.gains=[1, 2, 3, 4, 5]"])
    _, manifest2 = run_experiment(path, runs2[:1], raw2, base2, name, tmp_path / "p", sets=[])
    reason = not_judged(manifest2, catalogue_dir())
    assert reason is not None and "controllers.1.gains=" in reason and len(reason) < 300


def test_a_tuned_controller_is_not_judged_and_the_claims_leave_it_out(tmp_path):
    from npmdm_cli.report.claims import left_out

    base = {"experiment": "sine_sweep", "overrides": [], "resolved_config": {}}
    assert not_judged(base) is None
    tuned = {**base, "controller_overlay": "dfmrac_tuned"}
    assert not_judged(tuned) == (
        "sine_sweep ran with the tuned controller dfmrac_tuned (--controller-overlay)"
    )
    (tmp_path / "sine_sweep").mkdir()
    (tmp_path / "sine_sweep" / "manifest.json").write_text(json.dumps(tuned))
    (tmp_path / "weight_drift").mkdir()
    (tmp_path / "weight_drift" / "manifest.json").write_text(
        json.dumps({**base, "experiment": "weight_drift"})
    )
    assert left_out(tmp_path) == {"sine_sweep": not_judged(tuned)}
