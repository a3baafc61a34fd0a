"""What the parent of ``reproduce --jobs 2`` has imported when it forks the report child.

pandas is imported once, before the fork, when some experiment will be reported (the child
draws its tables and figures with it, the parent writes runs.csv with it); when every report
is reused from its stamp neither process needs it. A fresh interpreter each time: this test
session has long imported pandas.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]

PROBE = """
import sys
from pathlib import Path
import npmdm_cli.thesis.runs as R

class AtTheFork:
    def __init__(self, jobs, warm=True):
        print("pandas" in sys.modules, warm)
        raise SystemExit(0)

R.BackgroundReports = AtTheFork
R.run_catalogue([R.catalogue_dir() / "table02_sine_sim.yaml"], Path({out!r}), 2, print, None)
"""


@pytest.mark.parametrize("stamped", [False, True], ids=["to_report", "reused"])
def test_pandas_is_imported_before_the_fork_only_for_a_report(tmp_path, stamped) -> None:
    from npmdm_cli.report.stamp import STAMP

    if stamped:
        (tmp_path / "table02_sine_sim").mkdir()
        (tmp_path / "table02_sine_sim" / STAMP).write_text("{}")
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(out=str(tmp_path))],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    expected = "False False" if stamped else "True True"
    assert out.stdout.strip().splitlines()[-1] == expected
