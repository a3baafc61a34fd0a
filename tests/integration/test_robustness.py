"""Robustness of ``npmdm run``: what happens when things go wrong.

* a sweep killed (SIGKILL) or interrupted (SIGINT) by a real signal keeps only complete
  records, and the rerun computes exactly the missing runs and writes the same runs.csv;
* a crashed worker process is reported, and its runs are retried once;
* a sweep too large to hold is refused at once;
* results do not depend on the executor (--jobs 1, --jobs 2, Dask) nor on the other runs
  of the matrix;
* any config, valid or not, ends with exit 0, 1 or 2 and never a traceback (hypothesis);
* a diverging run is a failed run, not a crash;
* the run key includes the package version.

Tests that first pinned bugs found by this file (Ctrl-C inside the kernel, a crash charged
to innocent runs, booleans in number lists, dwell lengths) now guard their fixes.

Configs are tiny (0.05-0.2 s simulated) except the interruption sweep, whose runs are made
long enough (4 s simulated with 30 RK4 substeps per sample, a few tenths of a second of
wall time each) to be caught in the middle.
"""

from __future__ import annotations

import copy
import inspect
import json
import math
import multiprocessing
import os
import signal
import tempfile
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
    assert_no_traceback,
    cli,
    cli_cmd,
    read_manifest,
    read_runs,
    record_files,
    run_cli,
    run_in_subprocess,
    run_ok,
    session_process,
    tiny_config,
    wait_for_records,
    write_config,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import npmdm_cli
import npmdm_cli.study.matrix as matrix_mod
import npmdm_cli.study.rows as rows_mod
import npmdm_cli.study.runner as runner_mod
from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.study.matrix import expand

NAN = float("nan")
INF = float("inf")

# --------------------------------------------------------------------------------------
# 1. interrupt and resume, with real signals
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
# 2. a crashed worker is reported, and its runs are retried once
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


# --------------------------------------------------------------------------------------
# 3. a sweep too large to hold is refused, quickly
# --------------------------------------------------------------------------------------

HUGE_KEYS = ["reference.amplitude_m", "reference.frequency_hz", "sensor.noise_std_m", "seed"]


def _huge(kind: str) -> dict[str, Any]:
    lists = {
        "reference.amplitude_m": [1e-6 * (1 + i / 1000) for i in range(1000)],
        "reference.frequency_hz": [1.0 + i for i in range(1000)],
        "sensor.noise_std_m": [1e-9 * i for i in range(1000)],
        "seed": list(range(1000)),
    }
    if kind == "product":
        sweep = {"product": lists}
    else:  # three product axes times 100 zip rows, 100 values each (the file stays < 64 KiB)
        sweep = {
            "product": {k: lists[k][:100] for k in HUGE_KEYS[:3]},
            "zip": {"seed": lists["seed"][:100], "plant.k_atg": [100.0 + i for i in range(100)]},
        }
    return tiny_config(controllers=["pi_sfc"], sweep=sweep)


@pytest.mark.parametrize("kind", ["product", "zip"])
@pytest.mark.parametrize("command", ["validate", "run", "dry-run"])
def test_huge_sweep_is_refused_quickly(tmp_path: Path, kind: str, command: str) -> None:
    cfg_path = write_config(tmp_path / "huge.yaml", _huge(kind))
    out = tmp_path / "out"
    args = {
        "validate": ["validate", cfg_path],
        "run": ["run", cfg_path, "--out", out],
        "dry-run": ["run", cfg_path, "--out", out, "--dry-run"],
    }[command]
    # the bound is relative to a valid one-run validate in the same process (imports warm),
    # so a loaded machine does not fail it; refusing must not expand the 1e12-run matrix
    small = write_config(tmp_path / "small.yaml", amplitude_sweep([1e-6]))
    cli("validate", small)
    t0 = time.perf_counter()
    assert cli("validate", small).exit_code == 0
    reference = time.perf_counter() - t0
    t0 = time.perf_counter()
    result = cli(*args)
    elapsed = time.perf_counter() - t0
    assert result.exit_code == 2, result.output
    assert_no_traceback(result)
    n_runs = "1,000,000,000,000" if kind == "product" else "100,000,000"
    assert f"{n_runs} runs" in result.stderr, result.stderr
    assert f"{matrix_mod.MAX_RUNS:,}" in result.stderr
    assert all(line.startswith(str(cfg_path)) for line in result.stderr.splitlines())
    assert elapsed < 2.0 + 3 * reference, f"{elapsed:.2f} s (a valid validate: {reference:.2f} s)"
    assert not out.exists()


def test_max_runs_boundary(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.setattr(matrix_mod, "MAX_RUNS", 4)
    cfg = amplitude_sweep([1e-6, 2e-6])  # 2 scenarios x 2 controllers = 4 runs
    assert cli("validate", write_config(tmp_path / "four.yaml", cfg)).exit_code == 0
    cfg["controllers"] = ["pi_sfc", "dfmrac", "new_mrac"]
    result = cli("validate", write_config(tmp_path / "six.yaml", cfg))
    assert result.exit_code == 2
    assert "6 runs requested; the limit is 4" in result.stderr


# --------------------------------------------------------------------------------------
# 4. determinism across executors, and independence of the other runs
# --------------------------------------------------------------------------------------

EXEC_AMPLITUDES = [1e-6, 2e-6, 3e-6]


@pytest.fixture(scope="module")
def exec_sweep(tmp_path_factory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("exec")
    cfg_path = write_config(root / "exec.yaml", amplitude_sweep(EXEC_AMPLITUDES, duration_s=0.1))
    out = root / "jobs1"
    run_ok(cfg_path, out, "--jobs", "1")
    return cfg_path, out


def test_jobs_2_matches_jobs_1(exec_sweep, tmp_path: Path) -> None:
    cfg_path, ref = exec_sweep
    run_ok(cfg_path, tmp_path / "jobs2", "--jobs", "2")
    assert (tmp_path / "jobs2" / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()


def test_dask_local_cluster_matches_jobs_1(exec_sweep, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    cfg_path, ref = exec_sweep
    out = tmp_path / "dask"
    args = ("run", cfg_path, "--out", out, "--scheduler", "local", "--jobs", "2")
    proc = run_cli(*args, cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    assert (out / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()
    man = read_manifest(out)
    assert (man["scheduler"], man["n_computed"]) == ("local", 3 * 2)
    # the records the client wrote are reused by a local rerun
    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 0
    assert (out / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()


def test_run_does_not_depend_on_the_other_runs(exec_sweep, tmp_path: Path) -> None:
    _, ref = exec_sweep
    shared = EXEC_AMPLITUDES[1]
    one = tmp_path / "one"
    run_ok(write_config(tmp_path / "one.yaml", amplitude_sweep([shared], duration_s=0.1)), one)
    full = read_runs(ref)
    full = full[full["reference.amplitude_m"] == shared].reset_index(drop=True)
    single = read_runs(one)
    assert single["run_key"].tolist() == full["run_key"].tolist()
    pd.testing.assert_frame_equal(single, full)
    # without a sweep (the value written in the file) the key and the metrics are the same
    plain_cfg = tiny_config(duration_s=0.1)
    plain_cfg["reference"]["amplitude_m"] = shared
    plain = tmp_path / "plain"
    run_ok(write_config(tmp_path / "plain.yaml", plain_cfg), plain)
    flat = read_runs(plain)
    common = [c for c in flat.columns if c in full.columns]
    assert "reference.amplitude_m" not in flat.columns
    pd.testing.assert_frame_equal(flat[common], full[common])


# --------------------------------------------------------------------------------------
# 5. property: any config ends with exit 0, 1 or 2 and never a traceback
# --------------------------------------------------------------------------------------

FUZZ_BASE = tiny_config(name="fuzz")
#: (dotted path, candidate values): valid, out of range, wrong type, NaN/inf, booleans
#: and YAML-1.1 words. Values that would make a run slow (long durations, tiny sample
#: times, huge k_atg, many substeps) are left out.
MUTATIONS: list[tuple[str, list[Any]]] = [
    ("duration_s", [0.05, 0.1, 1e-5, 0.0, -0.05, NAN, INF, True, "NO", "0.05", None, [0.05]]),
    ("sample_time_s", [1e-4, 2e-4, 0.0, -1e-4, NAN, INF, False, "off", None]),
    ("seed", [0, 7, -1, 1.5, True, "NO", 2**64]),
    ("feedforward", [True, False, "off", "NO", 0, 1, 2, 0.5, None]),
    ("name", ["other", 5, None, ""]),
    ("description", ["x", 3, None]),
    ("reference.amplitude_m", [1e-6, 0.0, -1e-6, 1e-3, 1.0, NAN, INF, True, "1e-6", "NO"]),
    ("reference.frequency_hz", [5.0, 0.0, -5.0, 1e3, NAN, INF, True, "off"]),
    ("reference.kind", ["sine", "constant", "sinus", "", 3, None]),
    (
        "reference",
        [
            {"kind": "constant", "value_m": 1e-6},
            {"kind": "double_step", "height_m": 1e-6, "dwell_s": 0.01},
            {"kind": "multi_step", "waypoints_m": [0.0, 1e-6], "dwell_s": 0.01},
            {"kind": "multi_step", "waypoints_m": []},
            {},
            "sine",
            None,
        ],
    ),
    ("sensor.noise_std_m", [0.0, 1e-9, -1e-9, NAN, "off", True]),
    ("sensor.quantisation_m", [0.0, 5e-12, -1.0, INF]),
    ("plant.k_atg", [100.0, 1e4, 0.0, -1.0, NAN, True, "NO"]),
    ("plant.substeps", ["auto", 1, 2, 0, -3, 1.5, "two", True, None]),
    ("plant.saturation", [[-0.4, 0.75], [0.75, -0.4], [0.0, 0.0], [-0.4], [-1, 0, 1], "off"]),
    ("plant.position_bound_m", [0.1, 1e-12, 0.0, -0.1, INF]),
    ("plant.parameters", ["table10", "table1", "table99", 10, None]),
    ("plant.mass_kg", [1.0, 0.0, -1.0, NAN, True, "NO"]),
    ("plant.sign", ["atan", "exact", "off", True]),
    ("design.q_lqr", [[1.0, 1.0], [-1.0, 1.0, 1.0], [NAN, 1.0, 1.0], "NO"]),
    ("design.r_lqr", [0.0, -1.0, NAN, "NO", 1e-3]),
    ("design.mass_kg", [2.0, 1e-300, 0.0, True]),
    ("estimator.cutoff_hz", [1000.0, 500.0, 0.0, -1.0, NAN]),
    ("estimator.derivatives", ["analytic", "filter", "nope"]),
    ("estimator.discretisation", ["zoh", "bilinear", "tustin"]),
    ("dob.kind", ["none", "classical", "snr", "off", True]),
    (
        "metrics.window_s",
        [[0.0, None], [0.01, 0.04], [0.04, 0.01], [0.04999, None], [0.2, None], [-1, None]],
    ),
    ("metrics.position", ["measured", "true", "NO"]),
    ("traces.every", [1, 0, -1, 1.5]),
    (
        "controllers",
        [[], ["pi_sfc"], ["nope"], ["pi_sfc", "pi_sfc"], "pi_sfc", [None], [{"preset": 3}]],
    ),
    (
        "controllers.0",
        [
            {"preset": "nope"},
            {"preset": "dfmrac", "features": ["x9"]},
            {"preset": "dfmrac", "features": ["x1", "x2"], "gains": [1.0, 1.0], "omega": [0.5]},
            {"preset": "dfmrac", "features": ["x1", "x2"], "gains": [1.0, 1.0], "omega": [0.5] * 2},
            {"preset": "new_mrac", "gains": [1.0]},
            {"preset": "new_mrac", "gains": [10.0] * 6},
            {"preset": "dfmrac", "omega": [1.0] * 5},
            {"preset": "dfmrac", "omega": [-0.1] * 5},
            {"preset": "dfmrac", "delay_samples": 0},
            {"preset": "dfmrac", "delay_samples": 3},
            {"preset": "sigma_mrac", "sigma": -1.0},
            {"preset": "proj_mrac", "w_max": 0.5},
            {"preset": "dfmrac", "gains": [NAN] * 5},
            {"preset": "dfmrac", "gains": [INF] * 5},
            {"preset": "dfmrac", "gainz": [1.0] * 5},
            {"preset": "dfmrac", "law": "integral"},
            {"preset": "dfmrac", "law": "nope"},
            {"preset": "pi_sfc", "sign": "off"},
            {"preset": "dfmrac", "initial_weights": [0.0] * 5},
            {"preset": "dfmrac", "initial_weights": [0.0] * 2},
            {"preset": "e_mrac", "name": "pi_sfc"},
        ],
    ),
    ("controllers.1.gains", [[10.0] * 5, [1.0], [10.0] * 6, [-1.0] * 5, [0.0] * 5, "NO", 10.0]),
    ("controllers.1.preset", ["dfmrac_un", "taylor_mrac", "DFMRAC", "nope", None]),
    ("durations_s", [0.05]),
    ("plant.masss_kg", [1.0]),
    ("reference.amplitude", [1e-6]),
    ("controllers.1.gainz", [[1.0]]),
    ("extra", [{"a": 1}, None]),
    (
        "sweep",
        [
            {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
            {"product": {"plant.position_bound_m": [0.1, 1e-12]}},
            {"product": {"feedforward": [True, False]}},
            {"zip": {"reference.amplitude_m": [1e-6, 2e-6], "seed": [1, 2]}},
            {"zip": {"reference.amplitude_m": [1e-6], "seed": [1, 2]}},
            {"product": {"reference.amplitude_m": []}},
            {"product": {"nope.key": [1]}},
            {"product": {"reference.amplitude_m": [NAN]}},
            {"product": {"controllers.0.preset": ["pi_sfc"]}},
            {"product": {"reference.amplitude_m.x": [1]}},
            {"product": {"reference.amplitude_m": [1e-6]}, "zip": {"reference.amplitude_m": [1]}},
            {"prodct": {}},
            {"product": "abc"},
            [],
        ],
    ),
]


def set_path(data: Any, dotted: str, value: Any) -> None:
    """``data[a][b] = value`` for ``"a.b"``; a preset name in a list becomes a mapping.

    A path that crosses a scalar replaces it by a mapping; one that crosses a list with
    a non-index component or a missing index leaves ``data`` unchanged.
    """
    parts = dotted.split(".")
    cur = data
    for part in parts[:-1]:
        if isinstance(cur, list) and part.isdigit() and int(part) < len(cur):
            nxt = cur[int(part)]
            if not isinstance(nxt, (dict, list)):
                nxt = cur[int(part)] = {"preset": nxt} if isinstance(nxt, str) else {}
        elif isinstance(cur, dict):
            nxt = cur.get(part)
            if not isinstance(nxt, (dict, list)):
                nxt = cur[part] = {}
        else:
            return
        cur = nxt
    last = parts[-1]
    if isinstance(cur, list) and last.isdigit() and int(last) < len(cur):
        cur[int(last)] = value
    elif isinstance(cur, dict):
        cur[last] = value


mutation = st.sampled_from(MUTATIONS).flatmap(
    lambda entry: st.tuples(st.just(entry[0]), st.sampled_from(entry[1]))
)


def _check_outcome(cfg_path: Path, out: Path, validated, ran) -> None:
    for result in (validated, ran):
        assert_no_traceback(result)
    assert validated.exit_code in (0, 2), validated.output + validated.stderr
    assert ran.exit_code in (0, 1, 2), ran.output + ran.stderr
    assert (validated.exit_code == 2) == (ran.exit_code == 2), (validated.stderr, ran.stderr)
    if ran.exit_code == 2:
        lines = ran.stderr.splitlines()
        assert lines, "exit 2 without a message"
        for line in lines + validated.stderr.splitlines():
            assert line.startswith(str(cfg_path)), f"line does not name the file: {line!r}"
        assert not (out / "runs.csv").exists()
        return
    frame = read_runs(out)
    assert len(frame) == read_manifest(out)["n_runs"] > 0
    ok = frame["status"] == "ok"
    assert frame["status"].isin(["ok", "failed"]).all()
    assert np.isfinite(frame.loc[ok, "rmse_nm"]).all(), frame.loc[ok]
    if ran.exit_code == 0:
        assert ok.all()
    else:
        assert (~ok).any()
        reasons = frame.loc[~ok, "reason"]
        assert reasons.notna().all() and (reasons.str.len() > 0).all(), reasons
        for key in frame.loc[~ok, "run_key"]:
            assert f"failed: {key}" in ran.stderr


@settings(
    max_examples=25,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(st.lists(mutation, min_size=1, max_size=3))
def test_any_config_exits_0_1_or_2_without_traceback(mutations) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    for path, value in mutations:
        set_path(data, path, copy.deepcopy(value))
    with tempfile.TemporaryDirectory() as tmp:
        cfg_path = write_config(Path(tmp) / "fuzz.yaml", data)
        out = Path(tmp) / "out"
        validated = cli("validate", cfg_path)
        ran = cli("run", cfg_path, "--out", out)
        _check_outcome(cfg_path, out, validated, ran)


@pytest.mark.parametrize(
    "path, value",
    [
        ("controllers.1.gains", [True] * 5),
        ("design.q_lqr", [True, 1.0, 1.0]),
        ("plant.initial_state", [True, 0.0]),
        ("metrics.window_s", [0.0, True]),
    ],
)
def test_bool_inside_a_number_list_is_a_config_error(tmp_path: Path, path, value) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    set_path(data, path, value)
    cfg_path = write_config(tmp_path / "c.yaml", data)
    result = cli("validate", cfg_path)
    assert result.exit_code == 2, result.output
    assert path.split(".")[-1] in result.stderr


def test_multi_step_dwell_length_is_a_config_error(tmp_path: Path) -> None:
    ref = {"kind": "multi_step", "waypoints_m": [0.0, 1e-6], "dwell_s": [0.01, 0.01, 0.01]}
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config(reference=ref))
    result = cli("validate", cfg_path)
    assert result.exit_code == 2, result.output
    assert "dwell_s" in result.stderr


def test_degenerate_design_model_is_a_config_error(tmp_path: Path) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    set_path(data, "design.mass_kg", 1e-300)
    cfg_path = write_config(tmp_path / "c.yaml", data)
    for args in (["validate", cfg_path], ["run", cfg_path, "--out", tmp_path / "out"]):
        result = cli(*args)
        assert result.exit_code == 2, result.output + result.stderr
        assert result.stderr.startswith(f"{cfg_path}: design:")


@pytest.mark.parametrize(
    "top",
    [{"duration_s": 1e-5}, {"metrics": {"window_s": [0.04999, None]}}, {"sample_time_s": 1.0}],
    ids=["shorter-than-a-sample", "window-after-last-sample", "sample-time-over-duration"],
)
def test_empty_metrics_window_is_never_ok(tmp_path: Path, top: dict) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config(**top))
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out)
    assert_no_traceback(result)
    assert result.exit_code in (1, 2), result.output
    if result.exit_code == 1:
        frame = read_runs(out)
        assert (frame["status"] == "failed").all()
        assert frame["reason"].str.contains("no samples").all(), frame["reason"]


# --------------------------------------------------------------------------------------
# 6. a diverging run is reported, not fatal
# --------------------------------------------------------------------------------------

ABSURD = [1e30] * 5


@pytest.mark.parametrize("jobs", [1, 2])
def test_diverging_run_is_a_failed_run(tmp_path: Path, jobs: int) -> None:
    # a wide saturation lets the absurd adaptive gains act (the default [-0.4, 0.75] V
    # keeps even gains of 1e30 bounded: those runs end 'ok')
    cfg = tiny_config(
        duration_s=0.2,
        plant={"saturation": [-1e6, 1e6]},
        controllers=[
            "pi_sfc",
            "dfmrac",
            {"preset": "dfmrac", "name": "absurd_dfmrac", "gains": ABSURD},
            {"preset": "new_mrac", "name": "absurd_mrac", "gains": ABSURD},
        ],
    )
    cfg_path = write_config(tmp_path / "c.yaml", cfg)
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out, "--jobs", jobs)
    assert result.exit_code == 1, result.output + result.stderr
    assert_no_traceback(result)
    frame = read_runs(out).set_index("controller")
    for name in ("pi_sfc", "dfmrac"):
        assert frame.loc[name, "status"] == "ok"
        assert math.isfinite(frame.loc[name, "rmse_nm"])
    for name in ("absurd_dfmrac", "absurd_mrac"):
        assert frame.loc[name, "status"] == "failed"
        assert "diverged" in frame.loc[name, "reason"]
        assert math.isnan(frame.loc[name, "rmse_nm"])
        assert f"failed: {frame.loc[name, 'run_key']} {name}: diverged" in result.stderr
    man = read_manifest(out)
    assert (man["n_runs"], man["n_failed"]) == (4, 2)
    # the failed runs' records are kept: a rerun recomputes nothing
    again = cli("run", cfg_path, "--out", out)
    assert again.exit_code == 1
    assert read_manifest(out)["n_computed"] == 0


def test_tiny_position_bound_diverges_in_workers(tmp_path: Path) -> None:
    bound = "plant.position_bound_m"
    cfg = tiny_config(controllers=["pi_sfc"], sweep={"product": {bound: [0.1, 1e-12, 0.05]}})
    # a reference inside every bound (validate refuses one beyond it); the 1 nm noise then
    # drives |x1| past 1e-12 m at run time
    cfg["reference"]["amplitude_m"] = 1e-13
    cfg_path = write_config(tmp_path / "c.yaml", cfg)
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out, "--jobs", "2")
    assert result.exit_code == 1
    assert_no_traceback(result)
    frame = read_runs(out)
    bad = frame[bound] == 1e-12
    assert frame.loc[bad, "status"].eq("failed").all()
    assert frame.loc[bad, "reason"].str.contains("diverged").all()
    assert frame.loc[~bad, "status"].eq("ok").all()


# --------------------------------------------------------------------------------------
# 7. the run key includes the package version
# --------------------------------------------------------------------------------------


def test_run_key_includes_the_package_version(monkeypatch, tmp_path: Path) -> None:
    cfg = amplitude_sweep([1e-6, 2e-6])
    before = expand(cfg, "c.yaml")
    assert matrix_mod.__version__ == npmdm_cli.__version__
    monkeypatch.setattr(matrix_mod, "__version__", matrix_mod.__version__ + ".post1")
    after = expand(cfg, "c.yaml")
    assert len(before) == len(after) == 4
    assert {r.key for r in before}.isdisjoint({r.key for r in after})
    # only the key changes: the scenario and its noise are the same
    assert [r.noise_seed for r in before] == [r.noise_seed for r in after]
    assert [r.swept for r in before] == [r.swept for r in after]


def test_records_of_another_version_are_not_reused(monkeypatch, tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", amplitude_sweep([1e-6, 2e-6]))
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    old = read_runs(out)
    monkeypatch.setattr(matrix_mod, "__version__", "0.0.0.dev0")
    run_ok(cfg_path, out)
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (4, 0)
    new = read_runs(out)
    assert set(old["run_key"]).isdisjoint(set(new["run_key"]))
    assert len(record_files(out)) == 8  # both versions' records are kept
    pd.testing.assert_frame_equal(old.drop(columns="run_key"), new.drop(columns="run_key"))


def test_traces_at_another_decimation_are_recomputed(tmp_path: Path) -> None:
    """A run whose traces were kept every n samples is recomputed when asked for another n."""
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config())
    out = tmp_path / "out"
    for every, computed in ((1, True), (1, False), (5, True)):
        result = cli(
            "run", cfg_path, "--out", out, "--save-traces", "--set", f"traces.every={every}"
        )
        assert result.exit_code == 0, result.output
        manifest = json.loads((out / "manifest.json").read_text())
        assert (manifest["n_computed"] > 0) is computed, (every, manifest["n_computed"])
    frame = read_runs(out)
    trace = np.load(out / "traces" / f"{frame['run_key'][0]}.npz")
    assert trace["t"][1] - trace["t"][0] == pytest.approx(5 * 1e-4)
