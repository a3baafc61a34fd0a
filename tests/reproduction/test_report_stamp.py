"""The per-experiment report stamp: a reused render is byte-identical to a full one, and any
change of its inputs (runs.csv, an artefact) renders again."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.report import pages, stamp
from npmdm_cli.report.pages import report_experiment

ROOT = Path(__file__).resolve().parents[2]
NAME = "table02_sine_sim"


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory) -> Path:
    """``npmdm reproduce --only 2`` once: table02_sine_sim with comparison and claims."""
    out = tmp_path_factory.mktemp("stamp") / "results"
    result = CliRunner().invoke(
        app, ["reproduce", "--configs", str(ROOT / "configs"), "--results", str(out), "--only", "2"]
    )
    assert result.exit_code == 0, result.output
    return out


def _files(d: Path) -> dict[str, bytes]:
    return {
        p.relative_to(d).as_posix(): p.read_bytes()
        for p in sorted(d.rglob("*"))
        if p.is_file() and p.name != stamp.STAMP and "runs" not in p.relative_to(d).parts
    }


def _no_full_render(monkeypatch) -> None:
    def fail(*_a, **_k):
        raise AssertionError("rendered although the stamp is fresh")

    monkeypatch.setattr("npmdm_cli.report.pages.write_tables", fail)


def test_reused_render_is_byte_identical_to_a_full_one(reproduced, tmp_path, monkeypatch):
    d = tmp_path / NAME
    shutil.copytree(reproduced / NAME, d)
    assert (d / stamp.STAMP).is_file()
    with monkeypatch.context() as m:
        _no_full_render(m)
        reused = report_experiment(d)  # from the stamp
    cached = _files(d)
    assert {"comparison.csv", "report.md", "report.html", "plots/published.png"} <= set(cached)
    shutil.rmtree(d / "plots" / ".hash")
    stamp.clear(d)
    full = report_experiment(d)  # everything rendered again, figures too
    assert full == reused
    assert _files(d) == cached


def test_provenance_follows_the_manifest_without_a_render(reproduced, tmp_path, monkeypatch):
    d = tmp_path / NAME
    shutil.copytree(reproduced / NAME, d)
    manifest = json.loads((d / "manifest.json").read_text())
    manifest.update(finished="2099-01-01T00:00:00+00:00", n_reused=99, wall_s=0.5)
    (d / "manifest.json").write_text(json.dumps(manifest))
    with monkeypatch.context() as m:
        _no_full_render(m)
        report_experiment(d)
    assert "finished 2099-01-01T00:00:00+00:00" in (d / "report.md").read_text()
    cached = _files(d)
    stamp.clear(d)
    report_experiment(d)
    assert _files(d) == cached


def test_changed_runs_csv_invalidates_the_stamp_and_is_refused(reproduced, tmp_path):
    """A runs.csv edited by hand no longer matches the stamp, so the cached page is not
    used; and since it no longer matches its records either, the report refuses it (one
    ValueError naming the line and column) rather than showing the edited value."""
    d = tmp_path / NAME
    shutil.copytree(reproduced / NAME, d)
    runs = pd.read_csv(d / "runs.csv", dtype={"run_key": str})
    runs.loc[0, "rmse_nm"] = runs.loc[0, "rmse_nm"] * 3
    runs.to_csv(d / "runs.csv", index=False)
    digest, _, cached = pages._fresh(d)
    assert digest and cached is None
    with pytest.raises(ValueError, match="does not match its records: line 2 .*rmse_nm"):
        report_experiment(d)
    assert f"{runs.loc[0, 'rmse_nm']:.4g}" not in (d / "report.md").read_text()


def test_a_changed_or_missing_artefact_renders_again(reproduced, tmp_path, monkeypatch):
    d = tmp_path / NAME
    shutil.copytree(reproduced / NAME, d)
    original = (d / "comparison.csv").read_bytes()
    (d / "comparison.csv").write_text("edited by hand\n")
    digest, _, cached = pages._fresh(d)
    assert digest and cached is None
    report_experiment(d)
    assert (d / "comparison.csv").read_bytes() == original
    (d / "tables" / "rmse_nm.csv").unlink()
    report_experiment(d)
    assert (d / "tables" / "rmse_nm.csv").is_file()
