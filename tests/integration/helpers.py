"""Helpers shared by the integration tests of interruption, resumption and robustness.

Configs (:func:`tiny_config`, :func:`write_config`), the CLI in-process (:func:`cli`) or as a
subprocess in its own session (:func:`cli_cmd`, :func:`session_process`), and checks on an
experiment's records (:func:`record_files`, :func:`assert_complete_records`,
:func:`wait_for_records`). Imported by the integration tests and by the chaos suite
(``tests/chaos/chaos_helpers.py``).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.cli import app

REPO = Path(__file__).resolve().parents[2]
#: The line an interrupted run prints (cli.app.INTERRUPTED).
INTERRUPTED_MSG = "finished runs are kept"


def tiny_config(**top: Any) -> dict[str, Any]:
    """A small valid config: 0.05 s at 10 kHz, two controllers, sensor noise on."""
    cfg: dict[str, Any] = {
        "name": "robust",
        "duration_s": 0.05,
        "sample_time_s": 1e-4,
        "controllers": ["pi_sfc", "dfmrac"],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "sensor": {"noise_std_m": 1e-9},
    }
    cfg.update(top)
    return cfg


def amplitude_sweep(values: list[float], **top: Any) -> dict[str, Any]:
    return tiny_config(sweep={"product": {"reference.amplitude_m": list(values)}}, **top)


#: Table 3's set-up, shortened: the one-config catalogue of the ``--model`` tests.
TABLE3_TINY: dict[str, Any] = {
    "name": "table03_noise_sim",
    "table": "3",
    "duration_s": 0.05,
    "dob": {"kind": "none"},
    "sensor": {"noise_std_m": 1e-9},
    "controllers": ["old_mrac", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.7957747154594768},
}


def tiny_model_catalogue(d: Path, second_member: str = "loud") -> Path:
    """``d/configs``: :data:`TABLE3_TINY` and two overlays that differ in the sensor noise
    only (``quiet``, ``loud``), with the ensemble ``duo`` of both (its second member as
    ``second_member``: a name or ``loud.yaml``)."""
    write_config(d / "configs" / "table03_noise_sim.yaml", TABLE3_TINY)
    machine = d / "configs" / "machine"
    machine.mkdir(parents=True, exist_ok=True)
    (machine / "quiet.yaml").write_text("name: quiet\nplant: {sensor.noise_std_m: 2.0e-10}\n")
    (machine / "loud.yaml").write_text("name: loud\nplant: {sensor.noise_std_m: 4.0e-9}\n")
    (machine / "duo.yaml").write_text(
        f"name: duo\nstatus: ensemble\nmembers: [quiet, {second_member}]\nrule: a test pair\n"
    )
    return d


def write_config(path: Path, cfg: dict[str, Any]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


_RUNNER = CliRunner()


def cli(*args: Any):
    """Invoke the app in-process; every argument is passed as a string."""
    return _RUNNER.invoke(app, [str(a) for a in args])


def assert_no_traceback(result) -> None:
    assert "Traceback" not in result.output, result.output
    assert "Traceback" not in result.stderr, result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(
        result.exception
    )


def run_ok(cfg_path: Path, out: Path, *extra: Any):
    result = cli("run", cfg_path, "--out", out, *extra)
    assert result.exit_code == 0, f"exit {result.exit_code}\n{result.output}\n{result.stderr}"
    assert_no_traceback(result)
    return result


def read_runs(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "runs.csv", dtype={"run_key": str, "noise_seed": str, "reason": str})


def read_manifest(out: Path) -> dict[str, Any]:
    return json.loads((out / "manifest.json").read_text())


def record_files(out: Path) -> list[Path]:
    """The finished records ``runs/<key>.json`` (never the ``.<name>.*.tmp`` files)."""
    runs = out / "runs"
    if not runs.is_dir():
        return []
    return sorted(p for p in runs.glob("*.json") if not p.name.startswith("."))


def assert_complete_records(out: Path, keys: set[str]) -> list[dict[str, Any]]:
    """Every record is complete JSON for a run of the matrix, and the run succeeded."""
    records = []
    for path in record_files(out):
        text = path.read_text()
        try:
            rec = json.loads(text)
        except ValueError as exc:  # a partial record
            raise AssertionError(f"{path.name}: partial JSON ({exc}): {text[-200:]!r}") from None
        assert rec["run_key"] == path.stem
        assert rec["run_key"] in keys
        assert set(METRIC_COLUMNS) <= set(rec)
        # an interrupted run must not be recorded as a (permanently reused) failure
        assert rec["status"] == "ok", f"{path.name}: {rec['status']}: {rec.get('reason')}"
        records.append(rec)
    return records


def run_in_subprocess(cfg: Path, out: Path, cwd: Path, n_runs: int) -> tuple[bytes, list[str]]:
    """``npmdm run CFG --out OUT`` in a subprocess (exit 0 asserted): runs.csv and run keys."""
    proc = run_cli("run", cfg, "--out", out, cwd=cwd)
    assert proc.returncode == 0, proc.stderr
    keys = read_runs(out)["run_key"].tolist()
    assert len(keys) == n_runs
    return (out / "runs.csv").read_bytes(), keys


def subprocess_env() -> dict[str, str]:
    """The test's environment for a CLI subprocess: no progress bar, no ``--debug``, and
    this tree first on the import path whatever the working folder."""
    env = dict(os.environ)
    env["CI"] = "1"  # no progress bar
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH")) if p)
    env.pop("NPMDM_DEBUG", None)
    return env


def cli_cmd(*args: Any) -> list[str]:
    return [sys.executable, "-m", "npmdm_cli.cli", *[str(a) for a in args]]


def run_cli(*args: Any, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    """``npmdm ARGS`` in a subprocess (the test environment), output captured as text."""
    return subprocess.run(
        cli_cmd(*args),
        cwd=cwd,
        env=subprocess_env(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def run_reproduce(*args: Any, cwd: Path) -> subprocess.CompletedProcess:
    """``npmdm reproduce ARGS`` in a subprocess that ends without a traceback, in 0 or 1
    (1: a claim's experiment is missing from a shortened catalogue)."""
    proc = run_cli("reproduce", *args, cwd=cwd)
    assert proc.returncode in (0, 1), proc.stderr
    assert "Traceback" not in proc.stderr
    return proc


@contextlib.contextmanager
def session_process(args: list[str], cwd: Path) -> Iterator[subprocess.Popen]:
    """A CLI subprocess in its own session (process group); killed whatever happens."""
    proc = subprocess.Popen(
        args,
        cwd=cwd,
        env=subprocess_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        yield proc
    finally:
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
        with contextlib.suppress(ValueError):  # already communicated
            proc.communicate(timeout=60)
        # workers of a killed process group must not outlive it
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def wait_for_records(proc: subprocess.Popen, out: Path, n: int, timeout: float = 180.0) -> int:
    """Poll ``out/runs`` until at least ``n`` records exist; return how many."""
    deadline = time.monotonic() + timeout
    while True:
        count = len(record_files(out))
        if count >= n:
            return count
        if proc.poll() is not None:
            _, stderr = proc.communicate()
            pytest.fail(f"run ended (exit {proc.returncode}) before {n} records:\n{stderr}")
        if time.monotonic() > deadline:
            pytest.fail(f"fewer than {n} records after {timeout} s")
        time.sleep(0.01)
