"""``npmdm tune`` end to end on a tiny tuning, and its overlay accepted by ``npmdm run``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

from npmdm_cli.calibration.plans import CATALOGUE_DIR


def npmdm(cwd: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[3])}
    return subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", *args],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout,
    )  # fmt: skip


def test_tune_writes_results_and_an_overlay_that_run_applies(workdir):
    res = npmdm(workdir, "tune", "tiny_tune.yaml", "--results", "results")
    assert res.returncode == 0, res.stderr + res.stdout
    out = workdir / "results" / "tiny_tune"
    doc = json.loads((out / "tune.json").read_text())
    assert doc["status"] == "finished" and doc["n_evaluations"] == 3
    assert doc["history"][0]["parameters"] == {"gains.2": 1000.0}  # the first start: Table 12
    table = pd.read_csv(out / "comparison.csv")
    assert set(table["group"]) == {"training", "held_out"}
    assert set(table["metric"]) == {"rmse_nm", "max_error_nm"}
    assert "held_out" in res.stdout and "verdict bars" in res.stdout
    ov = yaml.safe_load((out / "tiny_tune.yaml").read_text())
    tuned = doc["parameters"]["gains.2"]
    assert ov["controller"]["preset"] == "dfmrac"
    assert ov["controller"]["gains"][2] == tuned
    assert ov["tuned"]["seed"] == 0 and ov["tuned"]["training"][0]["config"] == "sine_sweep"

    # the overlay replaces the dfmrac entry's gains in a catalogue config
    ov["controller"]["gains"][2] = 4321.0  # a value no preset has
    (workdir / "ov.yaml").write_text(yaml.safe_dump(ov))
    cfg = CATALOGUE_DIR / "table16_17_double_steps.yaml"
    run = npmdm(workdir, "run", str(cfg), "--controller-overlay", "ov.yaml",
                "--set", "duration_s=1.0", "--out", "run")  # fmt: skip
    assert run.returncode == 0, run.stderr + run.stdout
    assert "controller overlay tiny_tune (tuned): dfmrac gains" in run.stdout + run.stderr
    manifest = json.loads((workdir / "run" / "manifest.json").read_text())
    ctrls = manifest["resolved_config"]["controllers"]
    dfmrac = [c for c in ctrls if isinstance(c, dict) and c.get("preset") == "dfmrac"]
    assert dfmrac and dfmrac[0]["gains"][2] == 4321.0
    others = [c for c in ctrls if c not in dfmrac]
    assert others and all("4321" not in json.dumps(c) for c in others)


def test_run_refuses_an_overlay_for_a_controller_it_does_not_run(workdir):
    ov = {"name": "x", "controller": {"preset": "taylor_dfmrac"}}
    (workdir / "ov.yaml").write_text(yaml.safe_dump(ov))
    cfg = CATALOGUE_DIR / "table16_17_double_steps.yaml"
    run = npmdm(workdir, "run", str(cfg), "--controller-overlay", "ov.yaml", "--dry-run")
    assert run.returncode == 2
    assert "runs no taylor_dfmrac controller" in run.stderr + run.stdout
    assert "Traceback" not in run.stderr
