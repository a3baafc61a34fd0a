"""The in-process executors: serial, and numba threads over batches of prepared runs."""

from __future__ import annotations

import signal
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path
from typing import Any

import numba

from npmdm_cli.study.executors.base import POLL_S, Interrupted, Sink, StopFlag, worker_count
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.rows import base_row, execute, failed_row, finish_row
from npmdm_cli.study.simulation import prepare, run_batch


def serial(todo: list[Run], sink: Sink, trace_dir: str | None, stop: StopFlag) -> None:
    """One run after the other in this process; a signal stops after the run in flight."""
    for r in todo:
        stop.check()
        try:
            row = execute(r, Path(trace_dir) if trace_dir else None)
        except KeyboardInterrupt:  # raised by a handler other than ours (tests, embedding)
            raise Interrupted(stop.signum or signal.SIGINT) from None
        sink.finished(r, row)
    stop.check()


def cost_chunks(todo: list[Run], size: int) -> list[list[Run]]:
    """Runs in chunks of ``size`` of one DOB kind, by estimated cost (samples x substeps).

    Shortest first, so that a kill loses little and chunks are balanced; the order does
    not change any result (runs are independent; runs.csv is in matrix order).
    """

    def cost(r: Run) -> float:
        sub = r.scenario.plant.substeps
        return r.scenario.duration_s / r.scenario.sample_time_s * (sub if sub != "auto" else 1)

    by_kind: dict[str, list[Run]] = {}
    for r in sorted(todo, key=cost):
        by_kind.setdefault(str(r.scenario.dob.kind), []).append(r)
    return [g[i : i + size] for g in by_kind.values() for i in range(0, len(g), size)]


def threads(todo: list[Run], jobs: int, sink: Sink, stop: StopFlag) -> None:
    """Numba threads: :func:`simulation.run_batch` over chunks of ``jobs`` prepared runs.

    Records are written as each chunk returns, so a kill costs at most one chunk; a signal
    stops after the chunk in flight. No traces (the batch keeps none).
    """
    n = worker_count(jobs, len(todo))
    previous = numba.get_num_threads()
    numba.set_num_threads(max(1, min(n, numba.config.NUMBA_NUM_THREADS)))
    try:
        for group in cost_chunks(todo, n):
            stop.check()
            prepared: list[tuple[Run, Any]] = []
            for r in group:
                try:
                    prepared.append((r, prepare(r.scenario, r.ctrl, r.noise_seed)))
                except Exception as exc:  # noqa: BLE001 - reported as a failed run
                    row = failed_row(r, base_row(r), exc)
                    row.update(wall_s=0.0, noise_seed=str(r.noise_seed))  # as execute()
                    sink.finished(r, row)
            if not prepared:
                continue
            t0 = _clock()
            outs = run_batch([inp for _, inp in prepared])
            wall = (_clock() - t0) / len(prepared)
            for (r, inp), out in zip(prepared, outs, strict=True):
                row = base_row(r)
                try:
                    finish_row(r, row, inp, out)
                except Exception as exc:  # noqa: BLE001
                    failed_row(r, row, exc)
                row["wall_s"] = wall
                row["noise_seed"] = str(r.noise_seed)
                sink.finished(r, row)
        stop.check()
    finally:
        numba.set_num_threads(previous)


def _clock() -> float:
    return time.perf_counter()


def traced_threads(todo: list[Run], jobs: int, sink: Sink, trace_dir: str, stop: StopFlag) -> None:
    """Runs that keep traces on ``jobs`` Python threads of this process.

    The serial kernel releases the GIL (``nogil``), so the threads simulate in parallel;
    the rest of a run (prepare, metrics, the trace file) is numpy that mostly releases it
    too. No worker processes to fork and no kernel to load in each (a process pool costs
    0.3-1.5 s per experiment here). Each record is written as its run finishes; a signal
    cancels the runs not started and lets those in flight (at most ``jobs``) finish and
    be recorded.
    """
    workers = worker_count(jobs, len(todo))
    with ThreadPoolExecutor(workers, thread_name_prefix="npmdm-run") as pool:
        futs = {pool.submit(execute, r, Path(trace_dir)): r for r in todo}
        remaining = set(futs)
        try:
            while remaining:
                if stop:
                    for f in remaining:
                        f.cancel()
                done, remaining = wait(remaining, timeout=POLL_S, return_when=FIRST_COMPLETED)
                for f in done:
                    if not f.cancelled():
                        sink.finished(futs[f], f.result())
                remaining = {f for f in remaining if not f.cancelled()}
        except BaseException:
            for f in remaining:
                f.cancel()
            raise
    stop.check()
