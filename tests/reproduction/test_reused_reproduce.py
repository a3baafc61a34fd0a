"""``npmdm reproduce`` with every run reused: nothing is simulated, rendered or evaluated
again, the heavy libraries are not imported, and every file written is byte for byte what
a full call (no stamps) writes."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.report import stamp

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
HEAVY = ("numba", "scipy", "scipy.signal", "scipy.linalg", "matplotlib", "pandas")
STAMPS = (".claims-stamp.json", ".index-stamp.json", ".reproduce-stamp.json")


class _Fixed(datetime):
    """A clock that always says the same: both calls write the same provenance."""

    @classmethod
    def now(cls, tz=None):
        return datetime(2026, 12, 18, 12, 0, 0, tzinfo=tz)


def _reproduce(results: Path) -> str:
    args = ["reproduce", "--configs", str(CONFIGS), "--results", str(results), "--only", "2"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    return re.sub(r"in \d+\.\d s", "in X s", result.output)


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory) -> Path:
    """``npmdm reproduce --only 2`` once (table02_sine_sim: traces, comparison, claims)."""
    out = tmp_path_factory.mktemp("reused") / "results"
    _reproduce(out)
    return out


def _files(d: Path) -> dict[str, bytes]:
    """Every file written, less the records, the stamps and the manifest (its wall time)."""
    return {
        p.relative_to(d).as_posix(): p.read_bytes()
        for p in sorted(d.rglob("*"))
        if p.is_file()
        and "runs" not in p.relative_to(d).parts
        and ".hash" not in p.relative_to(d).parts
        and not p.name.endswith(".stamp.json")
        and p.name not in (stamp.STAMP, "manifest.json", *STAMPS)
    }


def _clear_stamps(d: Path) -> None:
    for p in list(d.rglob("*")):
        if p.is_file() and (p.name.endswith(".stamp.json") or p.name in (stamp.STAMP, *STAMPS)):
            p.unlink()
    for h in list(d.rglob(".hash")):
        shutil.rmtree(h)


def _nothing_recomputed(m: pytest.MonkeyPatch) -> None:
    def fail(*_a, **_k):
        raise AssertionError("recomputed although its stamp is fresh")

    for target in (
        "npmdm_cli.report.pages.write_tables",
        "npmdm_cli.report.pages.index_blocks",
        "npmdm_cli.report.pages.evaluate",
        "npmdm_cli.report.claims.evaluate",
        "npmdm_cli.thesis.reproduction.gather",
        "npmdm_cli.study.records.build_frame",
        "npmdm_cli.study.designs.make_design",
    ):
        m.setattr(target, fail)


def test_reused_reproduce_writes_what_a_full_one_writes(reproduced, tmp_path, monkeypatch):
    d = tmp_path / "results"
    shutil.copytree(reproduced, d)
    monkeypatch.setattr("npmdm_cli.study.experiment.datetime", _Fixed)
    _reproduce(d)  # the folder moved: the claims and the index page are stamped again
    with monkeypatch.context() as m:
        _nothing_recomputed(m)
        reused_out = _reproduce(d)
    reused = _files(d)
    assert {"claims.csv", "reproduction.csv", "report.html", "table02_sine_sim/runs.csv"} <= set(
        reused
    )
    _clear_stamps(d)
    full_out = _reproduce(d)  # runs.csv, tables, figures, claims, pages: all built again
    assert _files(d) == reused
    assert full_out == reused_out


def test_a_changed_input_is_recomputed(reproduced, tmp_path, monkeypatch):
    d = tmp_path / "results"
    shutil.copytree(reproduced, d)
    monkeypatch.setattr("npmdm_cli.study.experiment.datetime", _Fixed)
    _reproduce(d)
    claims = (d / "claims.csv").read_bytes()
    (d / "claims.csv").write_text("edited by hand\n")
    (d / "reproduction.csv").write_text("edited by hand\n")
    page = (d / "report.md").read_text()
    _reproduce(d)
    assert (d / "claims.csv").read_bytes() == claims
    assert (d / "reproduction.csv").read_text().startswith("experiment,")
    runs_csv = d / "table02_sine_sim" / "runs.csv"
    text = runs_csv.read_text()
    runs_csv.write_text(text.replace(",ok,", ",OK,", 1))
    _reproduce(d)
    assert runs_csv.read_text() == text  # rebuilt from the records
    assert (d / "report.md").read_text() == page


def test_reused_reproduce_imports_no_simulation_or_plotting_library(reproduced, tmp_path):
    d = tmp_path / "results"
    shutil.copytree(reproduced, d)
    _reproduce(d)
    script = (
        "import sys\n"
        "from npmdm_cli.cli import app\n"
        "try:\n"
        f"    app(['reproduce', '--configs', {str(CONFIGS)!r}, '--results', {str(d)!r},"
        " '--only', '2'])\n"
        "except SystemExit as exc:\n"
        "    assert not exc.code, exc.code\n"
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run(
        [sys.executable, "-c", "import json\n" + script],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    assert "0 computed, 3 reused" in result.stdout
    assert json.loads(result.stdout.strip().splitlines()[-1]) == []


def test_npmdm_report_of_an_unchanged_folder_reuses_its_index(reproduced, tmp_path, monkeypatch):
    from npmdm_cli.report.pages import report_all

    d = tmp_path / "results"
    shutil.copytree(reproduced, d)
    first = report_all(d)
    with monkeypatch.context() as m:
        _nothing_recomputed(m)
        assert report_all(d) == first
    reused = _files(d)
    assert "npmdm results" in (d / "report.md").read_text()
    _clear_stamps(d)
    assert report_all(d) == first
    assert _files(d) == reused
