"""Executes a run matrix: every run's record is written atomically as soon as it finishes.

Layout of an experiment's results directory::

    runs/<run_key>.json    one record per finished run (temporary file, then os.replace)
    traces/<run_key>.npz   signals, with --save-traces
    runs.csv               rebuilt from the records of the current matrix, never appended
    manifest.json          provenance

A run whose record exists is skipped unless ``force``; an interrupted sweep keeps every
finished run, and the rerun computes only what is missing.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.analysis.metrics import METRIC_COLUMNS, error_metrics
from npmdm_cli.engine import loop as K
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.simulation import RunOutput, prepare, run, run_batch


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file in the same folder and os.replace."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def window_slice(n: int, ts: float, window: tuple[float, float | None]) -> slice:
    """Samples of the metrics window ``[t0, t1)``."""
    t0, t1 = window
    i0 = min(n, int(np.ceil(t0 / ts - 1e-9)))
    i1 = n if t1 is None else min(n, int(np.ceil(t1 / ts - 1e-9)))
    return slice(i0, i1)


def _base_row(run_: Run) -> dict[str, Any]:
    return {
        "run_key": run_.key,
        "controller": run_.controller,
        "preset": run_.ctrl.preset,
        **{k: v for k, v in run_.swept.items()},
    }


def _finish_row(run_: Run, row: dict[str, Any], inputs, out: RunOutput) -> dict[str, Any]:
    """Metrics over the window, status and reason, from one kernel output."""
    cfg = run_.scenario
    sl = window_slice(inputs.n_steps, cfg.sample_time_s, cfg.metrics.window_s)
    e = out.e[sl]
    metrics = error_metrics(e, cfg.sample_time_s) if e.size else {}
    status = "ok" if out.status == K.STATUS_OK else "failed"
    reason = out.reason
    if status == "ok" and not e.size:
        status, reason = "failed", "the metrics window holds no samples"
    elif status == "ok" and not all(np.isfinite(v) for v in metrics.values()):
        status, reason = "failed", "non-finite error metrics"
    if status == "failed" and out.status != K.STATUS_OK:
        reason = f"{reason} at t={out.samples_done * cfg.sample_time_s:.4g} s"
    row.update(status=status, reason=reason)
    row.update({m: metrics.get(m, float("nan")) for m in METRIC_COLUMNS})
    row.update(
        substeps=out.substeps,
        samples=inputs.n_steps,
        w_final=json.dumps([float(x) for x in out.w_final]),
    )
    return row


def _failed_row(run_: Run, row: dict[str, Any], exc: BaseException) -> dict[str, Any]:
    row.update(status="failed", reason=f"{type(exc).__name__}: {exc}")
    row.update({m: float("nan") for m in METRIC_COLUMNS})
    return row


def interrupted(exc: BaseException | None) -> bool:
    """True if ``exc`` is, or was caused by, a KeyboardInterrupt.

    Ctrl-C while a compiled (numba) kernel runs surfaces as ``SystemError: CPUDispatcher(...)
    returned a result with an exception set``, chained to the KeyboardInterrupt.
    """
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def execute(run_: Run, trace_dir: Path | None = None) -> dict[str, Any]:
    """Simulate one run and return its record (a flat dict: the runs.csv row)."""
    cfg = run_.scenario
    t_wall = time.perf_counter()
    row = _base_row(run_)
    try:
        inputs = prepare(cfg, run_.ctrl, run_.noise_seed)
        trace_every = cfg.traces.every if trace_dir is not None else 0
        out = run(inputs, trace_every=trace_every)
        row["trace_every"] = trace_every
        _finish_row(run_, row, inputs, out)
        if trace_dir is not None and out.traces:
            trace_dir.mkdir(parents=True, exist_ok=True)
            tmp = trace_dir / f".{run_.key}.tmp.npz"
            np.savez_compressed(tmp, **out.traces)
            os.replace(tmp, trace_dir / f"{run_.key}.npz")
    except Exception as exc:  # a failing run is reported, never fatal to the sweep
        if interrupted(exc):  # Ctrl-C is not a failed run: nothing is recorded
            raise KeyboardInterrupt from exc
        _failed_row(run_, row, exc)
    row["wall_s"] = time.perf_counter() - t_wall
    row["noise_seed"] = str(run_.noise_seed)
    return row


def _threads(
    todo: list[Run],
    jobs: int,
    records_dir: str,
    rows: dict[str, dict[str, Any]],
    on_done: Callable[[dict[str, Any]], None] | None,
    chunk: int | None = None,
) -> None:
    """Run in numba threads: :func:`kernel.simulate_batch` over chunks of prepared runs.

    Runs are prepared in this process, grouped by filter shapes (the SNR-DOB has more
    states), and simulated ``chunk`` at a time (default ``4 * jobs``) in parallel threads;
    each record is written as soon as its chunk returns. No traces (the batch keeps none).
    """
    import numba

    chunk = chunk or 4 * max(1, jobs)
    previous = numba.get_num_threads()
    numba.set_num_threads(max(1, min(jobs, numba.config.NUMBA_NUM_THREADS)))
    try:
        for start in range(0, len(todo), chunk):
            group = todo[start : start + chunk]
            prepared: list[tuple[Run, Any]] = []
            for r in group:
                try:
                    prepared.append((r, prepare(r.scenario, r.ctrl, r.noise_seed)))
                except Exception as exc:  # noqa: BLE001 - reported as a failed run
                    _record(r, _failed_row(r, _base_row(r), exc), records_dir, rows, on_done)
            by_shape: dict[tuple, list[tuple[Run, Any]]] = {}
            for r, inp in prepared:
                by_shape.setdefault(inp.kernel.filters.dob.a.shape, []).append((r, inp))
            for items in by_shape.values():
                t0 = time.perf_counter()
                outs = run_batch([inp for _, inp in items])
                wall = (time.perf_counter() - t0) / len(items)
                for (r, inp), out in zip(items, outs, strict=True):
                    row = _base_row(r)
                    try:
                        _finish_row(r, row, inp, out)
                    except Exception as exc:  # noqa: BLE001
                        _failed_row(r, row, exc)
                    row["wall_s"] = wall
                    row["noise_seed"] = str(r.noise_seed)
                    _record(r, row, records_dir, rows, on_done)
    finally:
        numba.set_num_threads(previous)


def _write_record(records_dir: str | Path, key: str, row: dict[str, Any]) -> None:
    """A finished run's record, written atomically: ``runs/<key>.json``."""
    atomic_write_text(Path(records_dir) / f"{key}.json", json.dumps(row, default=float))


def _record(
    r: Run,
    row: dict[str, Any],
    records_dir: str,
    rows: dict[str, dict[str, Any]],
    on_done: Callable[[dict[str, Any]], None] | None,
) -> None:
    _write_record(records_dir, r.key, row)
    rows[r.key] = row
    if on_done:
        on_done(row)


def _work(run_: Run, records_dir: str, trace_dir: str | None) -> dict[str, Any]:
    row = execute(run_, Path(trace_dir) if trace_dir else None)
    _write_record(records_dir, run_.key, row)
    return row


def load_record(path: Path) -> dict[str, Any] | None:
    """A finished run's record, or None if missing or unreadable (then it is recomputed)."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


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

    ``scheduler`` None runs locally (``jobs`` worker processes); ``"local"`` starts an
    embedded Dask LocalCluster with ``jobs`` workers; any other value is the address of a
    Dask distributed scheduler. Locally, ``executor`` "threads" runs the kernel's parallel
    batch in numba threads (faster: 2.0x on 2 cores against 1.2-1.5x for processes, see
    benchmarks/results.md) and "processes" a process pool; runs that keep traces always use
    processes. Results do not depend on the executor.
    """
    records_dir = out_dir / "runs"
    records_dir.mkdir(parents=True, exist_ok=True)
    trace_dir = str(out_dir / "traces") if save_traces else None
    rows: dict[str, dict[str, Any]] = {}
    todo: list[Run] = []
    for r in runs:
        rec = None if force else load_record(records_dir / f"{r.key}.json")
        traces_ok = (
            not save_traces
            or (out_dir / "traces" / f"{r.key}.npz").exists()
            and rec is not None
            and rec.get("trace_every") == r.scenario.traces.every
        )  # traces kept at another decimation are recomputed
        if rec is not None and traces_ok:
            rows[r.key] = rec
            if on_done:
                on_done(rec)
        else:
            todo.append(r)
    if scheduler is not None and todo:
        _dask(todo, jobs, scheduler, str(records_dir), trace_dir, rows, on_done)
    elif jobs > 1 and len(todo) > 1 and executor == "threads" and not save_traces:
        _threads(todo, jobs, str(records_dir), rows, on_done)
    elif jobs <= 1 or len(todo) <= 1:
        for r in todo:
            rows[r.key] = _work(r, str(records_dir), trace_dir)
            if on_done:
                on_done(rows[r.key])
    else:
        _parallel(todo, jobs, str(records_dir), trace_dir, rows, on_done)
    frame = build_frame(runs, rows)
    return frame, len(todo)


def _dask(
    todo: list[Run],
    jobs: int,
    scheduler: str,
    records_dir: str,
    trace_dir: str | None,
    rows: dict[str, dict[str, Any]],
    on_done: Callable[[dict[str, Any]], None] | None,
) -> None:
    """Run on Dask: workers simulate, the client writes every record as it arrives.

    A lost worker's tasks are retried once by Dask (``retries=1``). Traces are written by
    the workers into ``trace_dir``, which must then be on a file system they share.
    """
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise RuntimeError("--scheduler needs Dask: pip install 'npmdm[dask]'") from None
    cluster = None
    if scheduler == "local":
        cluster = LocalCluster(
            n_workers=max(1, jobs), threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        futures = client.map(
            execute, todo, trace_dir=Path(trace_dir) if trace_dir else None, pure=False, retries=1
        )
        by_future = dict(zip(futures, todo, strict=True))
        for fut in as_completed(futures):
            r = by_future[fut]
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 - a lost task is a failed run, not a crash
                row = _failed_row(r, _base_row(r), exc)
                row["reason"] = f"dask: {row['reason']}"
                row["noise_seed"] = str(r.noise_seed)
            else:
                _write_record(records_dir, r.key, row)
            rows[r.key] = row
            if on_done:
                on_done(row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _crashed_row(r: Run) -> dict[str, Any]:
    row = _failed_row(r, _base_row(r), RuntimeError())
    row.update(reason="worker crashed twice", noise_seed=str(r.noise_seed))
    return row


def _parallel(
    todo: Iterable[Run],
    jobs: int,
    records_dir: str,
    trace_dir: str | None,
    rows: dict[str, dict[str, Any]],
    on_done: Callable[[dict[str, Any]], None] | None,
) -> None:
    """Process pool; a crashed worker's runs are retried once, each alone in a fresh
    process, so that a crash is charged only to the run that caused it (a broken pool
    fails every unfinished run, not only the one whose worker died)."""
    from concurrent.futures.process import BrokenProcessPool

    def finish(r: Run, row: dict[str, Any]) -> None:
        rows[r.key] = row
        if on_done:
            on_done(row)

    suspects: list[Run] = []
    futs: dict[Any, Run] = {}
    pool = ProcessPoolExecutor(max_workers=jobs)
    try:
        for r in todo:
            futs[pool.submit(_work, r, records_dir, trace_dir)] = r
        remaining = set(futs)
        while remaining:
            done, remaining = wait(remaining, return_when=FIRST_COMPLETED)
            for f in done:
                try:
                    finish(futs[f], f.result())
                except BrokenProcessPool:
                    suspects.append(futs[f])
    except BaseException:
        # Ctrl-C: cancel the queued runs here (the pool's own cancel_futures is lost once
        # the pool is garbage-collected) and do not wait for them
        for f in futs:
            f.cancel()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    # a broken pool fails every unfinished run: retry each alone, in its own process
    queue = deque(suspects)
    live: dict[Any, tuple[Run, ProcessPoolExecutor]] = {}
    try:
        while queue or live:
            while queue and len(live) < jobs:
                r = queue.popleft()
                one = ProcessPoolExecutor(max_workers=1)
                live[one.submit(_work, r, records_dir, trace_dir)] = (r, one)
            done, _ = wait(live, return_when=FIRST_COMPLETED)
            for f in done:
                r, one = live.pop(f)
                one.shutdown(wait=True)
                try:
                    finish(r, f.result())
                except BrokenProcessPool:
                    finish(r, _crashed_row(r))
    finally:
        for _, one in live.values():
            one.shutdown(wait=False, cancel_futures=True)


LEADING = ["run_key", "controller", "preset", "status", "reason"]
VOLATILE = ("wall_s", "trace_every")


def build_frame(runs: list[Run], rows: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """runs.csv in matrix order: keys and status, swept keys, metrics, bookkeeping."""
    swept = list(runs[0].swept) if runs else []
    ordered = [rows[r.key] for r in runs if r.key in rows]
    frame = pd.DataFrame(ordered)
    cols = LEADING + swept + list(METRIC_COLUMNS)
    # wall time stays in the per-run record only: runs.csv must be identical across reruns
    rest = [c for c in frame.columns if c not in cols and c not in VOLATILE]
    for c in cols:
        if c not in frame.columns:
            frame[c] = np.nan
    return frame[cols + rest]


def write_frame(frame: pd.DataFrame, path: Path) -> None:
    atomic_write_text(path, frame.to_csv(index=False, float_format="%.10g"))


def stderr_is_tty() -> bool:
    return sys.stderr.isatty()
