""":class:`npmdm_cli.report.background.BackgroundReports`: reports in a child process, in
order, failures raised in the parent, nothing left running after an error."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from npmdm_cli.report.background import BackgroundReports


def _fake_report(results_dir: Path) -> list[Path]:
    if results_dir.name == "slow":
        time.sleep(60)
    out = results_dir / "done.txt"
    with (results_dir.parent / "order.txt").open("a") as f:
        f.write(f"{results_dir.name}\n")
    out.write_text(f"{os.getpid()} {os.getpgid(0)}")
    return [out]


def _fake_stages(results_dir: Path):
    """As pages.report_stages: no figures; the page (and the order) at finish()."""
    if results_dir.name == "bad":
        raise ValueError(f"{results_dir / 'runs.csv'}: no column 'controller'")
    return [], lambda: _fake_report(results_dir)


@pytest.fixture(autouse=True)
def fake_report(monkeypatch):
    # the child is forked: it sees the patched function
    monkeypatch.setattr("npmdm_cli.report.background.report_stages", _fake_stages)


def _dirs(tmp_path: Path, *names: str) -> list[Path]:
    out = []
    for n in names:
        (tmp_path / n).mkdir()
        out.append(tmp_path / n)
    return out


def test_reports_run_in_a_child_in_submission_order(tmp_path):
    dirs = _dirs(tmp_path, "a", "b", "c")
    with BackgroundReports(jobs=2) as reports:
        for d in dirs:
            reports.submit(d)
    assert (tmp_path / "order.txt").read_text().split() == ["a", "b", "c"]
    pids = {(d / "done.txt").read_text() for d in dirs}
    assert len(pids) == 1  # one long-lived child
    pid, pgid = (int(x) for x in pids.pop().split())
    assert pid != os.getpid() and pgid == pid  # its own process group


def test_a_failed_report_raises_in_the_parent(tmp_path):
    a, bad, c = _dirs(tmp_path, "a", "bad", "c")
    with pytest.raises(ValueError, match="no column 'controller'"):
        with BackgroundReports(jobs=2) as reports:
            for d in (a, bad, c):
                reports.submit(d)
    assert (a / "done.txt").is_file()


def test_an_error_in_the_parent_kills_the_child_at_once(tmp_path):
    (slow,) = _dirs(tmp_path, "slow")
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with BackgroundReports(jobs=2) as reports:
            reports.submit(slow)
            child = reports._proc
            time.sleep(0.2)
            raise KeyboardInterrupt
    assert time.monotonic() - start < 10
    assert not child.is_alive() and child.exitcode is not None
    with pytest.raises(ProcessLookupError):
        os.killpg(child.pid, 0)  # no process of its group is left


def test_the_child_imports_the_report_modules_before_its_first_report(tmp_path):
    # a fresh interpreter: in this test process matplotlib may be imported already
    import subprocess
    import sys

    script = f"""
import sys
from pathlib import Path
import npmdm_cli.report.background as background
from npmdm_cli.report.background import BackgroundReports
assert "matplotlib.pyplot" not in sys.modules and "pandas" not in sys.modules

def stages(results_dir):
    (results_dir / "seen.txt").write_text(
        " ".join(m for m in ("matplotlib.pyplot", "pandas", "npmdm_cli.report.traces")
                 if m in sys.modules))
    return [], lambda: []

background.report_stages = stages
d = Path({str(tmp_path)!r})
with BackgroundReports(jobs=1) as reports:
    reports.submit(d)
"""
    subprocess.run([sys.executable, "-c", script], check=True, timeout=120)
    assert (tmp_path / "seen.txt").read_text().split() == [
        "matplotlib.pyplot",
        "pandas",
        "npmdm_cli.report.traces",
    ]


def _draw(path: Path, delay: float) -> None:
    if path.parent.name == "badfig":
        raise RuntimeError("figure failed")
    time.sleep(delay)
    path.write_text(f"{os.getpid()}")


def _stages_with_figures(results_dir: Path):
    from npmdm_cli.report.plots import Task

    (results_dir / "prepared.txt").write_text(f"{time.monotonic()}")
    pngs = [results_dir / f"f{i}.png" for i in range(3)]
    tasks = [Task([p], {"i": i}, _draw, (p, 0.3), cost=i) for i, p in enumerate(pngs)]

    def finish() -> list[Path]:
        assert all(p.is_file() for p in pngs)  # the pages come after every figure
        (results_dir / "finished.txt").write_text(f"{time.monotonic()}")
        return pngs

    return tasks, finish


def test_the_figures_of_every_experiment_share_one_pool_and_the_next_is_prepared_meanwhile(
    tmp_path, monkeypatch
):
    from npmdm_cli.report.plots import Task

    monkeypatch.setattr("npmdm_cli.report.background.report_stages", _stages_with_figures)
    dirs = _dirs(tmp_path, "a", "b", "c", "d")
    with BackgroundReports(jobs=2, warm=False) as reports:
        reports.submit(dirs[0])
        deadline = time.monotonic() + 60
        while not (dirs[0] / "finished.txt").is_file() and time.monotonic() < deadline:
            time.sleep(0.05)
        for d in dirs[1:]:  # handed over after the first is done: the same workers draw
            reports.submit(d)
        child = reports._proc.pid
    workers = {(d / f"f{i}.png").read_text() for d in dirs for i in range(3)}
    assert len(workers) == 2 and str(child) not in workers  # forked once, not per experiment
    # c's tables were written while b's figures were drawn
    assert float((tmp_path / "c" / "prepared.txt").read_text()) < float(
        (tmp_path / "b" / "finished.txt").read_text()
    )
    for d in dirs:  # each figure's sidecar: kept until its inputs change
        p = d / "f0.png"
        assert Task([p], {"i": 0}, _draw, (p, 0.3)).fresh()


def test_a_failed_figure_raises_in_the_parent(tmp_path, monkeypatch):
    monkeypatch.setattr("npmdm_cli.report.background.report_stages", _stages_with_figures)
    a, bad = _dirs(tmp_path, "a", "badfig")
    with pytest.raises(RuntimeError, match="figure failed"):
        with BackgroundReports(jobs=2, warm=False) as reports:
            reports.submit(a)
            reports.submit(bad)
    assert (a / "finished.txt").is_file() and not (bad / "finished.txt").exists()
