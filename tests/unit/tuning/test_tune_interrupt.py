"""Ctrl-C during ``npmdm tune`` keeps the best point so far: tune.json and the overlay."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml


def test_sigint_keeps_the_best_point(workdir):
    # differential evolution with a tolerance it never meets: it runs until interrupted
    text = (
        (workdir / "tiny_tune.yaml")
        .read_text()
        .replace(
            "method: least_squares, starts: 1", "method: differential_evolution, tolerance: 1.0e-12"
        )
    )
    (workdir / "tiny_tune.yaml").write_text(text)
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[3])}
    proc = subprocess.Popen(
        [sys.executable, "-m", "npmdm_cli.cli", "tune", "tiny_tune.yaml", "--budget", "100000",
         "--results", "results"],
        cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    doc_path = workdir / "results" / "tiny_tune" / "tune.json"
    deadline = time.monotonic() + 120
    while not doc_path.is_file() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
    time.sleep(1.0)  # a few evaluations more
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, out + err
    assert "interrupted; the best point so far is in" in err and "Traceback" not in err
    doc = json.loads(doc_path.read_text())
    assert doc["status"] == "interrupted" and doc["n_evaluations"] >= 1
    ov = yaml.safe_load((doc_path.parent / "tiny_tune.yaml").read_text())
    assert ov["status"] == "interrupted"
    assert ov["controller"]["gains"][2] == doc["parameters"]["gains.2"]
