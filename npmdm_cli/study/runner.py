"""Executes a run matrix: verified records are reused, every other run is computed and
its record written the moment it finishes (see :mod:`npmdm_cli.study.executors`).

A run whose record exists and verifies (:func:`records.verify_record`) is skipped unless
``force``; an interrupted sweep keeps every finished run, and the rerun computes only what
is missing. runs.csv is rebuilt from verified records and fresh rows only.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from npmdm_cli.control.laws import LAWS
from npmdm_cli.engine.plan import expect
from npmdm_cli.progress import REUSED
from npmdm_cli.study.executors.base import Sink, deferred_signals
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.records import (
    StorageError,
    build_frame,
    record_path,
    scenario_hash,
    storage_error,
    verify_record,
)
from npmdm_cli.study.traces import verify_trace

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["reusable", "run_matrix", "run_records"]


def _warn(line: str) -> None:
    print(f"npmdm: warning: {line}", file=sys.stderr, flush=True)


def reusable(
    runs: list[Run], out_dir: Path, save_traces: bool, warn: Callable[[str], None] = _warn
) -> tuple[dict[str, dict[str, Any]], list[Run]]:
    """``(verified records by key, runs to compute)``; one warning per rejected record.

    A key listed twice is computed once.
    """
    records_dir = out_dir / "runs"
    rows: dict[str, dict[str, Any]] = {}
    todo: dict[str, Run] = {}
    for r in runs:
        if r.key in rows or r.key in todo:
            continue
        path = record_path(records_dir, r.key)
        rec, problem = verify_record(path, r, scenario_hash(r))
        if problem:
            warn(f"{path}: {problem}; recomputing")
        traces_ok = not save_traces or rec is not None and _trace_ok(out_dir, r, rec, warn)
        if rec is not None and traces_ok:
            rows[r.key] = rec
        else:
            todo[r.key] = r
    return rows, list(todo.values())


def _trace_ok(out_dir: Path, r: Run, rec: dict[str, Any], warn: Callable[[str], None]) -> bool:
    """True if ``rec``'s trace is there, at the decimation asked for, as it was written."""
    if rec.get("trace_every") != r.scenario.traces.every:
        return False  # traces kept at another decimation are recomputed
    path = out_dir / "traces" / f"{r.key}.npz"
    if not path.exists() and "trace_sha256" not in rec:
        return False  # run before without traces: nothing to warn about
    problem = verify_trace(path, rec)
    if problem:
        warn(f"{path}: {problem}; recomputing its run")
    return problem is None


def run_records(
    runs: list[Run],
    out_dir: Path,
    jobs: int = 1,
    force: bool = False,
    save_traces: bool = False,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    scheduler: str | None = None,
    executor: str = "threads",
) -> tuple[dict[str, dict[str, Any]], int]:
    """Run every missing run of ``runs``; return ``(record by run key, number computed)``.

    What :func:`run_matrix` does, without building the runs.csv frame (see there). The
    executors (and with them numba and the simulation) are imported only when a run has
    to be computed.
    """
    records_dir = out_dir / "runs"
    try:
        records_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise storage_error(records_dir, exc) from None
    trace_dir = str(out_dir / "traces") if save_traces else None
    if force:
        rows: dict[str, dict[str, Any]] = {}
        todo = list({r.key: r for r in runs}.values())
    else:
        rows, todo = reusable(runs, out_dir, save_traces)
    if on_done:
        for rec in rows.values():  # marked, so that a progress pace leaves them out
            on_done({**rec, REUSED: True})
    if not todo:
        return rows, 0
    expect(LAWS[r.ctrl.law] for r in todo)  # a matrix with a robust law: one loop for all
    sink = Sink(str(records_dir), rows, on_done)
    try:
        _execute(todo, jobs, sink, trace_dir, scheduler, executor, save_traces)
    except StorageError as exc:
        kept = sum(1 for k in rows if record_path(records_dir, k).is_file())
        if kept:
            raise StorageError(
                f"{exc}; {kept} finished run(s) kept under {records_dir} (rerun to resume)", 1
            ) from None
        raise
    return rows, len(todo)


def _execute(todo, jobs, sink, trace_dir, scheduler, executor, save_traces) -> None:
    """Hand ``todo`` to the executor :func:`run_matrix` describes."""
    # late: the executors import the engine's numba code; validate and reused runs need none
    from npmdm_cli.study.executors import dask_cluster, local, pool

    with deferred_signals() as stop:
        if scheduler is not None:
            dask_cluster.dask(todo, jobs, scheduler, sink, trace_dir, stop)
        elif jobs > 1 and len(todo) > 1 and executor == "threads" and save_traces:
            local.traced_threads(todo, jobs, sink, str(trace_dir), stop)
        elif jobs > 1 and len(todo) > 1 and executor == "threads":
            local.threads(todo, jobs, sink, stop)
        elif jobs <= 1 or len(todo) <= 1:
            local.serial(todo, sink, trace_dir, stop)
        else:
            pool.processes(todo, jobs, sink, trace_dir, stop)


def run_matrix(
    runs: list[Run],
    out_dir: Path,
    jobs: int = 1,
    force: bool = False,
    save_traces: bool = False,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    scheduler: str | None = None,
    executor: str = "threads",
) -> tuple[pd.DataFrame, int]:
    """Run every missing run of ``runs``; return ``(runs.csv frame, number computed)``.

    ``scheduler`` None runs locally; ``"local"`` starts an embedded Dask LocalCluster with
    ``jobs`` workers; any other value is the address of a Dask distributed scheduler.
    Locally, ``executor`` "threads" runs the kernel's parallel batch in numba threads
    (faster: 2.0x on 2 cores against 1.2-1.5x for processes, see benchmarks/results.md),
    or, for runs that keep traces, the serial kernel (which releases the GIL) on Python
    threads; "processes" is a process pool. Workers are capped at ``min(jobs, runs,
    CPUs)``. Results do not depend on the executor.

    Raises
    ------
    executors.Interrupted
        On SIGINT or SIGTERM, once every finished run is recorded.
    executors.SchedulerError
        If ``scheduler`` cannot be used.
    records.StorageError
        If a record or a trace cannot be written (exit code 1 when finished runs are kept).
    """
    rows, computed = run_records(
        runs, out_dir, jobs, force, save_traces, on_done, scheduler, executor
    )
    return build_frame(runs, rows), computed
