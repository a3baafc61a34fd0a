"""Claims evaluate only with their data; the catalogue is package data; --only is checked."""

from __future__ import annotations

import io
from pathlib import Path

import pandas as pd
import pytest

from npmdm_cli.progress import LineProgress, plural
from npmdm_cli.published.claims import CLAIMS
from npmdm_cli.published.evaluation import evaluate, verdict
from npmdm_cli.thesis.reproduction import claim_rows
from npmdm_cli.thesis.runs import CATALOGUE, CatalogueError, catalogue_dir, select


def test_every_claim_names_catalogue_experiments():
    for claim in CLAIMS:
        assert claim.needs, claim.text
        assert set(claim.needs) <= set(CATALOGUE), claim.text


def test_claims_without_their_data_are_not_run(tmp_path):
    frame = evaluate(tmp_path)
    assert len(frame) == len(CLAIMS)
    assert frame["holds"].isna().all()
    assert frame["note"].str.startswith("not run: needs ").all()
    assert not frame["note"].str.contains("Error").any()
    assert {verdict(v) for v in frame["holds"]} == {"not run"}
    lines = claim_rows(frame)
    assert all(line.strip().startswith("not run") for line in lines)


@pytest.mark.parametrize(
    "value,text", [(True, "holds"), ("False", "does not hold"), (None, "not run")]
)
def test_verdict_words(value, text):
    assert verdict(value) == text


def test_catalogue_is_shipped_with_the_package():
    d = catalogue_dir()
    assert d.name == "catalogue" and d.parent.name == "thesis"
    assert all((d / f"{stem}.yaml").is_file() for stem in CATALOGUE)
    expected = pd.read_csv(d / "expected" / "reproduction.csv")
    assert set(expected["experiment"]) <= set(CATALOGUE)


def test_only_an_unknown_table_lists_the_valid_ones():
    with pytest.raises(CatalogueError) as err:
        select(catalogue_dir(), [99])
    assert "99" in str(err.value)
    assert "valid tables: 2, 3, 4, 5, 6" in str(err.value)
    assert [p.stem for p in select(catalogue_dir(), [2])] == ["table02_sine_sim"]


def test_missing_catalogue_folder_names_the_cause(tmp_path):
    with pytest.raises(CatalogueError, match="no such folder"):
        select(tmp_path / "configs", None)
    with pytest.raises(CatalogueError, match="holds none of the catalogue configs"):
        select(tmp_path, None)


def test_progress_lines_with_eta_every_few_seconds():
    now = [0.0]
    out = io.StringIO()
    p = LineProgress(
        "sine_sweep", 4, stream=out, interval_s=5.0, clock=lambda: now[0],
        compile_clock=lambda: 0.0, compile_end=lambda: None,
    )  # fmt: skip
    now[0] = 1.0
    p.advance()  # within the interval: silent
    now[0] = 6.0
    p.advance()
    now[0] = 7.0
    p.advance()
    now[0] = 8.0
    p.advance()  # the last one always prints
    lines = out.getvalue().splitlines()
    assert lines == [
        "sine_sweep: 2/4 runs (50%), 6 s elapsed, ETA 10 s",  # 5 s a run after the first
        "sine_sweep: 4/4 runs (100%), 8 s elapsed",
    ]
    assert plural(1, "run") == "1 run" and plural(2, "run") == "2 runs"


def test_git_provenance_is_the_package_s_checkout_from_any_directory(tmp_path, monkeypatch):
    import subprocess

    from npmdm_cli.study.experiment import INSTALLED, git_provenance

    root = Path(__file__).resolve().parents[3]
    monkeypatch.chdir(tmp_path)  # not a checkout: the package's own still is
    found = git_provenance()
    if (root / ".git").exists():
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip
        assert found["git_revision"] == head and found["code_source"] == str(root)
    not_a_checkout = {"git_revision": None, "git_dirty": None, "code_source": INSTALLED}
    assert git_provenance(tmp_path) == not_a_checkout
    # a package installed inside another repository is not that repository's code
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "site").mkdir()
    assert git_provenance(tmp_path / "site") == not_a_checkout


def test_claims_are_evaluated_after_the_last_runs_before_the_reports_are_waited_for(
    tmp_path, monkeypatch
):
    # the claims read only runs.csv and traces, so reproduce evaluates them while the
    # report child may still draw the last experiment (a cold reproduce)
    from npmdm_cli.thesis import runs as R

    events: list[str] = []

    class Reports:
        def __init__(self, jobs, warm):
            events.append(f"warm {warm}")

        def submit(self, d):
            events.append(f"report {d.name}")

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            events.append("reports done")

    def build_runs(path, sets, loaded=None, records_dir=None):
        return {}, {}, [object()], path.stem

    def run_experiment(path, runs, raw, base, name, out, **kw):
        events.append(f"run {name}")
        return None, {"n_failed": 0, "n_computed": 1, "n_reused": 0, "wall_s": 0.0}

    monkeypatch.setattr(R, "BackgroundReports", Reports)
    monkeypatch.setattr(R, "build_runs", build_runs)
    monkeypatch.setattr(R, "run_experiment", run_experiment)
    monkeypatch.setattr(R, "git_provenance", lambda: {})
    paths = [tmp_path / "a.yaml", tmp_path / "b.yaml"]
    names, failed = R.run_catalogue(
        paths, tmp_path, 2, lambda line: None, None, after_runs=lambda: events.append("claims")
    )
    assert names == ["a", "b"] and failed == 0
    runs = ["run a", "report a", "run b", "report b", "claims", "reports done"]
    assert events == ["warm True", *runs]  # nothing reported yet: the child warms up
    for name in ("a", "b"):  # every experiment has a report stamp: likely all reused
        (tmp_path / name).mkdir()
        (tmp_path / name / ".report-stamp.json").write_text("{}")
    events.clear()
    R.run_catalogue(paths, tmp_path, 2, lambda line: None, None, after_runs=lambda: None)
    assert events[0] == "warm False"
