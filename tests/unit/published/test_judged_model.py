"""``reproduce --model M`` judges its own folder (``models/M/``) under M, and only there."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from npmdm_cli.calibration.output import overlay_sets, read_overlay
from npmdm_cli.calibration.registry import model_record, shipped
from npmdm_cli.calibration.registry import resolve as resolve_overlay
from npmdm_cli.published.evaluation import claims_held
from npmdm_cli.published.judged import model_sets, not_judged
from npmdm_cli.published.tables import table
from npmdm_cli.report.claims import write_claims
from npmdm_cli.study.experiment import build_runs, resolved_config
from npmdm_cli.thesis.reproduction import claim_rows
from npmdm_cli.thesis.runs import catalogue_dir

MODEL = "machine_cv_h3"
T89 = "table08_09_sine_frequency_1mm"


def _overlay(name: str = MODEL) -> Path:
    return resolve_overlay(name, Path(__file__).resolve().parents[3] / "configs")


def _manifest(experiment: str = T89, extra: list[str] | None = None, **more) -> dict:
    """A manifest as ``reproduce --model machine_cv_h3`` records it (``extra``: own --set)."""
    path = _overlay()
    sets = overlay_sets(path, experiment) + list(extra or [])
    _, base, _, _ = build_runs(catalogue_dir() / f"{experiment}.yaml", sets)
    record = model_record(path, read_overlay(path))
    return {"experiment": experiment, "overrides": sets, "model": record,
            "resolved_config": resolved_config(base), **more}  # fmt: skip


def test_model_sets_are_the_overlays_own_for_every_catalogue_experiment():
    """The rule reads the model's sets from the manifest as the overlay puts them in."""
    stems = sorted(p.stem for p in catalogue_dir().glob("*.yaml"))
    singles = [n for n, p in shipped().items() if "members:" not in p.read_text()]
    assert MODEL in singles and len(stems) > 10
    for name in singles:
        path = _overlay(name)
        record = model_record(path, read_overlay(path))
        for stem in stems:
            assert model_sets(record, stem) == overlay_sets(path, stem), (name, stem)


def test_a_model_run_is_judged_under_its_model_and_nowhere_else():
    m = _manifest()
    assert not_judged(m) == f"{T89} ran under the machine model {MODEL}"  # the nominal verdict
    assert not_judged(m, expected_model=MODEL) is None
    assert not_judged(m, catalogue_dir(), expected_model=MODEL) is None
    assert not_judged(m, expected_model="machine") == (
        f"{T89} ran under the machine model {MODEL}, not machine"
    )
    # a --set of its own, or a tuned controller, stays out under the model too
    own = _manifest(extra=["duration_s=2.0"])
    assert not_judged(own, expected_model=MODEL) == f"{T89} ran with --set duration_s=2.0"
    assert "duration_s=2.0" in not_judged({**own, "overrides": m["overrides"]},
                                          catalogue_dir(), expected_model=MODEL)  # fmt: skip
    tuned = {**m, "controller_overlay": "dfmrac_tuned"}
    assert "tuned controller" in not_judged(tuned, expected_model=MODEL)
    nominal = {"experiment": T89, "overrides": [], "model": {"name": "nominal"}}
    assert not_judged(nominal, expected_model=MODEL) == (
        f"{T89} ran under the nominal model, not {MODEL}"
    )


def _t89_folder(root: Path, manifest: dict) -> Path:
    """Table 8/9 runs whose metrics are the published values (the claims on them hold)."""
    d = root / T89
    d.mkdir(parents=True)
    pub = pd.concat([table(8), table(9)])
    runs = pub.pivot_table(index=["row_value", "controller"], columns="metric", values="value")
    runs = runs.reset_index().rename(columns={"row_value": "reference.frequency_hz"})
    runs["preset"], runs["status"] = runs["controller"], "ok"
    runs.to_csv(d / "runs.csv", index=False)
    (d / "manifest.json").write_text(json.dumps(manifest))
    return root


@pytest.mark.parametrize("extra", [None, ["duration_s=2.0"]])
def test_the_model_folders_claims_are_judged_under_the_model(tmp_path, extra):
    root = _t89_folder(tmp_path / "models" / MODEL, _manifest(extra=extra))
    claims = pd.read_csv(write_claims(root, MODEL))
    t89 = claims[claims["claim"].str.startswith("Sine 1 mm")]
    assert len(t89) == 4
    if extra is None:
        held, run = claims_held(claims)
        assert run == 4 and held == 4
        assert t89["note"].isna().all()
    else:  # a nominal rule unchanged: a --set of its own leaves the experiment out
        assert claims_held(claims) == (0, 0)
        assert (t89["note"] == f"not judged: {T89} ran with --set duration_s=2.0").all()
    # the nominal verdict of the same folder leaves the model's run out, and says so
    nominal = pd.read_csv(write_claims(root))
    assert claims_held(nominal) == (0, 0)
    lines = [line for line in claim_rows(nominal) if "Sine 1 mm" in line]
    assert len(lines) == 4
    for line in lines:
        assert line.startswith("  not judged ")
        assert f"({T89} ran under the machine model {MODEL})" in line
        assert "not run" not in line and "[bar: " not in line
