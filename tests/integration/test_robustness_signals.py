"""Robustness of ``npmdm run`` under signals and crashes.

* a sweep killed (SIGKILL) or interrupted (SIGINT) by a real signal keeps only complete
  records, and the rerun computes exactly the missing runs and writes the same runs.csv;
* a Ctrl-C inside the compiled kernel is an interruption, not a failed run;
* a crashed worker process is reported, and its runs are retried once; the crash is
  charged only to its own run.

The interruption sweep's runs are made long enough (4 s simulated with 30 RK4 substeps per
sample, a few tenths of a second of wall time each) to be caught in the middle.
"""

from __future__ import annotations

import inspect
import json
import multiprocessing
import os
import signal
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from helpers import (  # noqa: I001  (tests/integration/helpers.py)
    INTERRUPTED_MSG,
    amplitude_sweep,
    assert_complete_records,
    cli_cmd,
    read_manifest,
    record_files,
    run_cli,
    run_in_subprocess,
    session_process,
    tiny_config,
    wait_for_records,
    write_config,
)

import npmdm_cli.study.rows as rows_mod
import npmdm_cli.study.runner as runner_mod
from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.study.matrix import expand

# --------------------------------------------------------------------------------------
# interrupt and resume, with real signals
# --------------------------------------------------------------------------------------

N_LONG = 20
#: A few tenths of a second of wall time per run, ~90 % of it inside the compiled kernel
#: (many RK4 substeps per sample, few samples), where a Ctrl-C is most likely to land.
LONG_DURATION_S = 4.0
LONG_SUBSTEPS = 30


def long_config() -> dict[str, Any]:
    amplitudes = [round((i + 1) * 1e-7, 12) for i in range(N_LONG)]
    return {
        "name": "long",
        "duration_s": LONG_DURATION_S,
        "plant": {"substeps": LONG_SUBSTEPS},
        "controllers": ["pi_sfc"],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "sensor": {"noise_std_m": 1e-9},
        "sweep": {"product": {"reference.amplitude_m": amplitudes}},
    }


@pytest.fixture(scope="module")
def long_sweep(tmp_path_factory) -> tuple[Path, bytes, list[str]]:
    """The long sweep's config, and runs.csv and keys of an uninterrupted subprocess run."""
    root = tmp_path_factory.mktemp("long")
    cfg_path = write_config(root / "long.yaml", long_config())
    runs_csv, keys = run_in_subprocess(cfg_path, root / "reference", root, N_LONG)
    return cfg_path, runs_csv, keys


def _interrupt(cfg_path: Path, out: Path, sig: int, jobs: int) -> tuple[int, str, int]:
    """Start a run, signal its process group once 3 records exist; ``(rc, stderr, n)``.

    The signal is sent a little after a record appears, so that it lands inside the next
    run's kernel rather than in its (Python) set-up.
    """
    with session_process(cli_cmd("run", cfg_path, "--out", out, "--jobs", jobs), out.parent) as p:
        present = wait_for_records(p, out, 3)
        time.sleep(0.12)
        os.killpg(p.pid, sig)
        _, stderr = p.communicate(timeout=120)
    return p.returncode, stderr, present


def _resume_and_compare(cfg_path: Path, out: Path, reference: bytes, keys: list[str]) -> None:
    """Plant a bogus temporary record, rerun without --force, compare with the reference."""
    present = {p.stem for p in record_files(out)}
    missing = [k for k in keys if k not in present]
    assert missing, "the run finished before the signal: make the runs longer"
    # a complete-looking temporary file must never be taken for a record
    bogus = {"run_key": missing[0], "controller": "pi_sfc", "preset": "pi_sfc", "status": "ok"}
    bogus.update({m: 12345.0 for m in METRIC_COLUMNS})
    (out / "runs" / f".{missing[0]}.json.planted.tmp").write_text(json.dumps(bogus))

    proc = run_cli("run", cfg_path, "--out", out, cwd=out.parent)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (len(missing), N_LONG - len(missing))
    assert f"{len(missing)} computed, {N_LONG - len(missing)} reused" in proc.stdout
    assert (out / "runs.csv").read_bytes() == reference
    assert {p.stem for p in record_files(out)} == set(keys)


def test_sigkill_keeps_complete_records_and_resume_matches(long_sweep, tmp_path: Path) -> None:
    cfg_path, reference, keys = long_sweep
    out = tmp_path / "killed"
    rc, _, present = _interrupt(cfg_path, out, signal.SIGKILL, jobs=1)
    assert rc == -signal.SIGKILL
    records = assert_complete_records(out, set(keys))
    assert present <= len(records) < N_LONG
    assert not (out / "manifest.json").exists()
    _resume_and_compare(cfg_path, out, reference, keys)


def test_sigkill_with_jobs_2_kills_workers_and_resume_matches(long_sweep, tmp_path) -> None:
    cfg_path, reference, keys = long_sweep
    out = tmp_path / "killed2"
    rc, _, _ = _interrupt(cfg_path, out, signal.SIGKILL, jobs=2)
    assert rc == -signal.SIGKILL
    assert len(assert_complete_records(out, set(keys))) < N_LONG
    _resume_and_compare(cfg_path, out, reference, keys)


def test_sigint_exits_130_keeps_records_and_resume_matches(long_sweep, tmp_path) -> None:
    cfg_path, reference, keys = long_sweep
    out = tmp_path / "interrupted"
    rc, stderr, _ = _interrupt(cfg_path, out, signal.SIGINT, jobs=1)
    assert "Traceback" not in stderr
    assert rc == 130, stderr
    assert INTERRUPTED_MSG in stderr
    assert len(assert_complete_records(out, set(keys))) < N_LONG
    _resume_and_compare(cfg_path, out, reference, keys)


def test_sigint_with_jobs_2_stops_promptly(long_sweep, tmp_path: Path) -> None:
    cfg_path, reference, keys = long_sweep
    out = tmp_path / "interrupted2"
    rc, stderr, present = _interrupt(cfg_path, out, signal.SIGINT, jobs=2)
    assert "Traceback" not in stderr
    assert rc == 130, stderr
    assert INTERRUPTED_MSG in stderr
    # at most the runs in flight or already handed to a worker may still finish
    assert len(assert_complete_records(out, set(keys))) <= present + 2 * 2 + 1
    _resume_and_compare(cfg_path, out, reference, keys)


def test_ctrl_c_inside_the_kernel_is_not_a_failed_run(monkeypatch, tmp_path: Path) -> None:
    """A real SIGINT-like KeyboardInterrupt delivered while the compiled kernel runs."""
    cfg = tiny_config(
        controllers=["pi_sfc"], duration_s=LONG_DURATION_S, plant={"substeps": LONG_SUBSTEPS}
    )
    (run_,) = expand(cfg, "c.yaml")
    rows_mod.execute(expand(tiny_config(controllers=["pi_sfc"]), "w.yaml")[0])  # JIT warm
    real_run = rows_mod.run

    def raise_interrupt(signum, frame):
        raise KeyboardInterrupt

    def run_with_alarm(*args, **kwargs):
        signal.setitimer(signal.ITIMER_REAL, 0.05)  # fires inside the kernel
        return real_run(*args, **kwargs)

    old = signal.signal(signal.SIGALRM, raise_interrupt)
    monkeypatch.setattr(rows_mod, "run", run_with_alarm)
    try:
        row = rows_mod.execute(run_)
    except KeyboardInterrupt:
        row = None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert row is None, f"Ctrl-C became a {row['status']} run: {row['reason']}"


# --------------------------------------------------------------------------------------
# a crashed worker is reported, and its runs are retried once
# --------------------------------------------------------------------------------------

needs_fork = pytest.mark.skipif(
    multiprocessing.get_start_method() != "fork",
    reason="the in-process monkeypatch reaches the workers only when they are forked",
)
CRASH_AMPLITUDES = [round((i + 1) * 1e-6, 12) for i in range(8)]


def run_in_processes(runs: list, out: Path, **kwargs: Any):
    """``run_matrix`` with ``jobs=2`` on the process pool (not the numba-thread executor)."""
    if "executor" in inspect.signature(runner_mod.run_matrix).parameters:
        kwargs["executor"] = "processes"
    return runner_mod.run_matrix(runs, out, jobs=2, **kwargs)


def _crash_runs() -> list:
    return expand(amplitude_sweep(CRASH_AMPLITUDES, controllers=["pi_sfc"]), "crash.yaml")


def _crash_on(monkeypatch, key: str, marker: Path | None, others_s: float = 0.0) -> None:
    """Make the worker running ``key`` die: once (``marker``) or every time (None).

    The other runs first sleep ``others_s``, so that they are surely in flight when the
    crash breaks the pool.
    """
    real_execute = rows_mod.execute

    def crashing(run_, trace_dir=None):
        if run_.key == key and (marker is None or not marker.exists()):
            if marker is not None:
                marker.write_text("crashed")
            os._exit(17)
        time.sleep(others_s)
        return real_execute(run_, trace_dir)

    monkeypatch.setattr(rows_mod, "execute", crashing)


@needs_fork
def test_worker_crash_once_is_retried(monkeypatch, tmp_path: Path) -> None:
    runs = _crash_runs()
    expected, _ = runner_mod.run_matrix(runs, tmp_path / "plain", jobs=1)
    marker = tmp_path / "crashed.marker"
    _crash_on(monkeypatch, runs[1].key, marker)
    done: list[str] = []
    frame, computed = run_in_processes(
        runs, tmp_path / "out", on_done=lambda row: done.append(row["run_key"])
    )
    assert marker.exists(), "the worker never crashed"
    assert computed == len(runs)
    assert (frame["status"] == "ok").all(), frame[["run_key", "status", "reason"]]
    assert sorted(done) == sorted(r.key for r in runs)  # each run reported exactly once
    assert {p.stem for p in record_files(tmp_path / "out")} == {r.key for r in runs}
    pd.testing.assert_frame_equal(frame, expected)


@needs_fork
def test_worker_crashing_every_time_is_reported(monkeypatch, tmp_path: Path) -> None:
    runs = _crash_runs()
    bad = runs[1].key
    _crash_on(monkeypatch, bad, None)
    frame, _ = run_in_processes(runs, tmp_path / "out")
    assert frame["run_key"].tolist() == [r.key for r in runs]
    row = frame.set_index("run_key").loc[bad]
    assert row["status"] == "failed"
    assert row["reason"] == "worker crashed twice"
    assert np.isnan(row["rmse_nm"])
    # nothing is recorded for it: a rerun tries again
    assert bad not in {p.stem for p in record_files(tmp_path / "out")}
    others = frame[frame["run_key"] != bad]
    assert others["status"].isin(["ok", "failed"]).all()
    assert (others.loc[others["status"] == "failed", "reason"] == "worker crashed twice").all()


@needs_fork
def test_worker_crash_is_charged_only_to_its_run(monkeypatch, tmp_path: Path) -> None:
    runs = _crash_runs()
    bad = runs[1].key
    _crash_on(monkeypatch, bad, None, others_s=0.2)
    frame, _ = run_in_processes(runs, tmp_path / "out")
    others = frame[frame["run_key"] != bad]
    assert (others["status"] == "ok").all(), others[["run_key", "status", "reason"]]
    assert {p.stem for p in record_files(tmp_path / "out")} == {r.key for r in runs} - {bad}
