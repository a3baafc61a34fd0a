"""The process-pool executor: each worker writes its run's record the moment it finishes.

Workers ignore SIGINT (the parent decides) and die with their parent (``PR_SET_PDEATHSIG``);
a crashed worker's runs are retried once, each alone in a fresh process.
"""

from __future__ import annotations

import contextlib
import os
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from npmdm_cli.engine import inputs as I
from npmdm_cli.engine.loop import load_kernel
from npmdm_cli.study import rows as rows_mod  # looked up at each call: tests patch it
from npmdm_cli.study.executors.base import POLL_S, Sink, StopFlag, worker_count
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.records import write_record
from npmdm_cli.study.rows import base_row, failed_row
from npmdm_cli.study.simulation import prepare
from npmdm_cli.util.workers import kill_pool, signals_held, worker_init


def _work(run_: Run, records_dir: str, trace_dir: str | None) -> dict[str, Any]:
    """In a worker: run, write the record at once, return the row."""
    row = rows_mod.execute(run_, Path(trace_dir) if trace_dir else None)
    write_record(records_dir, run_.key, row)
    return row


def _load_kernel(r: Run, traces: bool) -> None:
    """Load (or compile) the kernel for ``r``'s argument types here, without running it.

    Forked pool workers inherit the loaded machine code; otherwise every worker of every
    pool loads it from numba's cache itself (about a second each on a busy machine). Any
    problem is left to the workers, which report it as the run's failure.
    """
    with contextlib.suppress(Exception):
        inp = prepare(r.scenario, r.ctrl, r.noise_seed)
        every = max(1, r.scenario.traces.every) if traces else 0
        out = I.outputs(inp.n_steps, inp.n_features, every)
        load_kernel(inp.kernel, out, every)


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(workers, initializer=worker_init, initargs=(os.getpid(),))


def _crashed_row(r: Run) -> dict[str, Any]:
    row = failed_row(r, base_row(r), RuntimeError())
    row.update(reason="worker crashed twice", noise_seed=str(r.noise_seed))
    return row


def processes(
    todo: list[Run], jobs: int, sink: Sink, trace_dir: str | None, stop: StopFlag
) -> None:
    """Process pool; each worker writes its run's record the moment it finishes.

    A crashed worker's runs are retried once, each alone in a fresh process, so that a
    crash is charged only to the run that caused it (a broken pool fails every unfinished
    run, not only the one whose worker died).
    """
    workers = worker_count(jobs, len(todo))
    suspects: list[Run] = []
    _load_kernel(todo[0], trace_dir is not None)
    pool = _new_pool(workers)
    try:
        with signals_held():  # the first submit forks every worker
            futs = {pool.submit(_work, r, sink.records_dir, trace_dir): r for r in todo}
        remaining = set(futs)
        while remaining:
            stop.check()
            done, remaining = wait(remaining, timeout=POLL_S, return_when=FIRST_COMPLETED)
            for f in done:
                try:
                    sink.finished(futs[f], f.result(), write=False)
                except BrokenProcessPool:
                    suspects.append(futs[f])
    except BaseException:
        kill_pool(pool)
        raise
    pool.shutdown(wait=True)
    queue = deque(suspects)
    live: dict[Any, tuple[Run, ProcessPoolExecutor]] = {}
    try:
        while queue or live:
            stop.check()
            while queue and len(live) < workers:
                r = queue.popleft()
                one = _new_pool(1)
                with signals_held():
                    live[one.submit(_work, r, sink.records_dir, trace_dir)] = (r, one)
            done, _ = wait(live, timeout=POLL_S, return_when=FIRST_COMPLETED)
            for f in done:
                r, one = live.pop(f)
                one.shutdown(wait=True)
                try:
                    sink.finished(r, f.result(), write=False)
                except BrokenProcessPool:
                    sink.finished(r, _crashed_row(r), write=False)  # not recorded: rerun
    finally:
        for _, one in live.values():
            kill_pool(one)
