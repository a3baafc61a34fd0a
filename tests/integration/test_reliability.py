"""Reliability of ``npmdm run`` under every executor: real signals on real subprocesses.

For the serial path (``--jobs 1``), the numba-thread batch (``--jobs 2``), the process pool
(``--jobs 2 --save-traces``) and Dask (``--scheduler local``):

* SIGINT and SIGTERM at a random point exit 130 / 143 with one short line, no traceback,
  no segfault, and only complete records; the rerun computes the rest and writes a
  runs.csv identical to that of a clean serial run;
* kill -9 of the parent alone leaves no process of its session alive (no orphaned worker),
  and the rerun gives the same runs.csv.

The random points come from ``NPMDM_TEST_SEED`` (default: the time), printed on failure.
Runs are short (2 s simulated with 30 RK4 substeps: about 0.2 s of wall time each).
"""

from __future__ import annotations

import os
import random
import re
import signal
import time
from pathlib import Path
from typing import Any

import pytest
from helpers import (  # tests/integration/helpers.py
    INTERRUPTED_MSG,
    assert_complete_records,
    cli_cmd,
    record_files,
    run_cli,
    run_in_subprocess,
    session_process,
    wait_for_records,
    write_config,
)

N_RUNS = 8
#: Seconds to wait for the first records: a cold numba cache compiles the batch kernel first.
WAIT_S = 600.0
SEED = int(os.environ.get("NPMDM_TEST_SEED", time.time_ns() % 2**31))
RNG = random.Random(SEED)

#: executor name -> extra ``npmdm run`` arguments
EXECUTORS: dict[str, list[str]] = {
    "serial": ["--jobs", "1"],
    "threads": ["--jobs", "2"],
    "processes": ["--jobs", "2", "--save-traces"],
    "dask": ["--jobs", "2", "--scheduler", "local"],
}


PROGRESS_LINE = re.compile(r"^\S+: \d+/\d+ runs? \(")


def sweep_config() -> dict[str, Any]:
    return {
        "name": "reliable",
        "duration_s": 2.0,
        "plant": {"substeps": 30},
        "controllers": ["pi_sfc", "dfmrac"],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "sensor": {"noise_std_m": 1e-9},
        "traces": {"every": 50},
        "sweep": {
            "product": {"reference.amplitude_m": [(i + 1) * 1e-7 for i in range(N_RUNS // 2)]}
        },
    }


def needs(executor: str) -> None:
    if executor == "dask":
        pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> tuple[Path, bytes, set[str]]:
    """The config, and runs.csv and keys of a clean serial run."""
    root = tmp_path_factory.mktemp("reliable")
    cfg = write_config(root / "reliable.yaml", sweep_config())
    runs_csv, keys = run_in_subprocess(cfg, root / "clean", root, N_RUNS)
    return cfg, runs_csv, set(keys)


def session_pids(sid: int) -> list[int]:
    """Live processes of session ``sid`` (zombies excluded)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if int(fields[3]) == sid and fields[0] != "Z":  # fields: state ppid pgrp session
            pids.append(int(entry.name))
    return pids


def rerun_matches(cfg: Path, out: Path, executor: str, reference: bytes, keys: set[str]) -> None:
    """Resume with the same executor: only what is missing is computed; same runs.csv."""
    present = len(record_files(out))
    proc = run_cli("run", cfg, "--out", out, *EXECUTORS[executor], cwd=out.parent)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    assert "warning" not in proc.stderr, proc.stderr  # every kept record verifies
    assert f"{N_RUNS - present} computed, {present} reused" in proc.stdout, proc.stdout
    assert (out / "runs.csv").read_bytes() == reference
    assert {p.stem for p in record_files(out)} == keys


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("executor", list(EXECUTORS))
def test_signal_at_a_random_point_keeps_finished_runs(clean, tmp_path, executor, sig) -> None:
    needs(executor)
    cfg, reference, keys = clean
    out = tmp_path / "out"
    after, pause = RNG.randint(1, 3), RNG.uniform(0.0, 0.3)
    why = f"NPMDM_TEST_SEED={SEED}: {sig.name} after {after} records + {pause:.2f} s"
    with session_process(cli_cmd("run", cfg, "--out", out, *EXECUTORS[executor]), tmp_path) as p:
        wait_for_records(p, out, after, timeout=WAIT_S)
        time.sleep(pause)
        os.killpg(p.pid, sig)  # the whole group, as a terminal's Ctrl-C does
        t0 = time.monotonic()
        _, stderr = p.communicate(timeout=120)
        stopped_s = time.monotonic() - t0
    assert "Traceback" not in stderr, f"{why}\n{stderr}"
    if p.returncode == 0:  # the signal came after the last run: nothing to resume
        assert len(record_files(out)) == N_RUNS, why
        return
    assert p.returncode == 128 + sig, f"{why}: exit {p.returncode}\n{stderr}"
    # piped, the progress display prints 'NAME: done/total runs ...' lines; besides those the
    # interruption is one line
    messages = [line for line in stderr.strip().splitlines() if not PROGRESS_LINE.match(line)]
    assert len(messages) == 1 and INTERRUPTED_MSG in messages[0], stderr
    assert stopped_s < 30, f"{why}: took {stopped_s:.1f} s to stop"
    assert len(assert_complete_records(out, keys)) >= after, why
    # left behind = still there after a grace period: a helper such as multiprocessing's
    # resource tracker ends on its own once its pipe to the exited parent closes
    deadline = time.monotonic() + 10
    while session_pids(p.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = session_pids(p.pid)
    assert not left, f"{why}: processes left behind: {[_cmdline(q) for q in left]}"
    rerun_matches(cfg, out, executor, reference, keys)


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_text().replace("\0", " ")[:200]
    except OSError:
        return f"{pid} (gone)"


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["threads", "processes", "dask"])
def test_kill_9_of_the_parent_leaves_no_worker_and_rerun_matches(clean, tmp_path, executor) -> None:
    needs(executor)
    cfg, reference, keys = clean
    out = tmp_path / "out"
    with session_process(cli_cmd("run", cfg, "--out", out, *EXECUTORS[executor]), tmp_path) as p:
        wait_for_records(p, out, RNG.randint(1, 2), timeout=WAIT_S)
        os.kill(p.pid, signal.SIGKILL)  # the parent alone: its workers must follow
        p.wait(timeout=60)
        deadline = time.monotonic() + 20
        while session_pids(p.pid) and time.monotonic() < deadline:
            time.sleep(0.2)
        left = session_pids(p.pid)
        assert not left, f"orphans: {[Path(f'/proc/{q}/cmdline').read_text() for q in left]}"
    assert_complete_records(out, keys)
    rerun_matches(cfg, out, executor, reference, keys)
