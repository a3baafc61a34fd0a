"""Traces over the run budget are refused before any run (one line, exit 2), never recorded
as a failed run."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_an_over_budget_trace_is_a_usage_error(tmp_path):
    cfg = tmp_path / "tb.yaml"
    cfg.write_text(
        "name: tb\nduration_s: 3000.0\ncontrollers: [pi_sfc]\n"
        "reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 1.0}\n"
        "traces: {every: 1}\n"
    )
    out = tmp_path / "out"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "npmdm_cli.cli",
            "run",
            str(cfg),
            "--save-traces",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    assert result.returncode == 2, result.stderr
    (line,) = result.stderr.strip().splitlines()
    assert "traces.every" in line and "GiB budget (raise traces.every)" in line
    assert "Traceback" not in result.stderr
    assert not list(out.rglob("*.json"))  # no record, failed or not
