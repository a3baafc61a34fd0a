""":class:`npmdm_cli.report.background.BackgroundReports`: reports in a child process, in
order, failures raised in the parent, nothing left running after an error."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from npmdm_cli.report.background import BackgroundReports


def _fake_report(results_dir: Path, jobs: int = 1) -> list[Path]:
    if results_dir.name == "bad":
        raise ValueError(f"{results_dir / 'runs.csv'}: no column 'controller'")
    if results_dir.name == "slow":
        time.sleep(60)
    out = results_dir / "done.txt"
    with (results_dir.parent / "order.txt").open("a") as f:
        f.write(f"{results_dir.name}\n")
    out.write_text(f"{os.getpid()} {os.getpgid(0)} {jobs}")
    return [out]


@pytest.fixture(autouse=True)
def fake_report(monkeypatch):
    # the child is forked: it sees the patched function
    monkeypatch.setattr("npmdm_cli.report.background.report_experiment", _fake_report)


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
    pid, pgid, jobs = (int(x) for x in pids.pop().split())
    assert pid != os.getpid() and pgid == pid and jobs == 2  # its own process group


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

def report(results_dir, jobs=1):
    (results_dir / "seen.txt").write_text(
        " ".join(m for m in ("matplotlib.pyplot", "pandas", "npmdm_cli.report.traces")
                 if m in sys.modules))

background.report_experiment = report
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
