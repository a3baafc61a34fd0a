"""One run's row (its record, and its line of runs.csv): simulate, then metrics and status."""

from __future__ import annotations

import contextlib
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from npmdm_cli.analysis.metrics import METRIC_COLUMNS, error_metrics
from npmdm_cli.engine import codes as K  # the status codes
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.packing import window_slice
from npmdm_cli.study.records import StorageError, scenario_hash, storage_error
from npmdm_cli.study.scenario import scenario_recovery
from npmdm_cli.study.simulation import RunOutput, nominal_error, prepare, run
from npmdm_cli.study.traces import trace_digest


def base_row(run_: Run) -> dict[str, Any]:
    """The identity of a run: key, controller, swept values and its scenario's hash."""
    return {
        "run_key": run_.key,
        "controller": run_.controller,
        "preset": run_.ctrl.preset,
        **{k: v for k, v in run_.swept.items()},
        "scenario_hash": scenario_hash(run_),
    }


def finish_row(run_: Run, row: dict[str, Any], inputs, out: RunOutput) -> dict[str, Any]:
    """Metrics over the window, status and reason, from one kernel output."""
    cfg = run_.scenario
    if out.metrics is not None:  # a streamed run: its metrics came with it
        metrics, n_window = out.metrics, out.window_samples
    else:
        e = out.e[window_slice(inputs.n_steps, cfg.sample_time_s, cfg.metrics.window_s)]
        metrics, n_window = (error_metrics(e, cfg.sample_time_s) if e.size else {}), e.size
    status = "ok" if out.status == K.STATUS_OK else "failed"
    reason = out.reason
    if status == "ok" and not n_window:
        status, reason = "failed", "the metrics window holds no samples"
    elif status == "ok" and not all(np.isfinite(v) for v in metrics.values()):
        status, reason = "failed", "non-finite error metrics"
    if status == "failed" and out.status != K.STATUS_OK:
        reason = f"{reason} at t={out.samples_done * cfg.sample_time_s:.4g} s"
    row.update(status=status, reason=reason)
    row.update({m: metrics.get(m, float("nan")) for m in METRIC_COLUMNS})
    if cfg.scenario is not None:  # peak error and recovery after each event
        row.update(scenario_recovery(cfg, out.e, nominal_error(cfg, run_.ctrl, run_.noise_seed)))
    row.update(
        substeps=out.substeps,
        samples=inputs.n_steps,
        w_final=json.dumps([float(x) for x in out.w_final]),
        saturation_fraction=float(out.saturation_fraction),
        w_norm_max=float(out.w_norm_max),
    )
    return row


def failed_row(run_: Run, row: dict[str, Any], exc: BaseException) -> dict[str, Any]:
    """A run that raised: status failed, the exception as its reason, NaN metrics.

    Raises
    ------
    StorageError
        If ``exc`` is one, or an OSError: a disk or file problem is not the run's result, and a
        failed record would be reused by every rerun.
    """
    if isinstance(exc, StorageError):  # from a worker (pool, Dask): the same one line
        raise exc
    if isinstance(exc, OSError):
        raise storage_error(getattr(exc, "filename", None) or run_.key, exc) from exc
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


#: The scalars a trace keeps beside its signals: the run's metric window (end NaN: the
#: run's end) and the decimation (every ``trace_every``-th sample is kept).
TRACE_SETTINGS = ("window_start_s", "window_end_s", "trace_every")


def trace_settings(window_s: tuple[float, float | None], every: int) -> dict[str, np.ndarray]:
    """The 0-d arrays of :data:`TRACE_SETTINGS` for a trace file.

    A trace exported to CSV (``npmdm export-trace``) carries them as ``# npmdm`` lines,
    so that ``npmdm metrics`` evaluates it over the run's window, not a default one.
    """
    t0, t1 = window_s
    return {
        "window_start_s": np.array(float(t0)),
        "window_end_s": np.array(np.nan if t1 is None else float(t1)),
        "trace_every": np.array(int(every)),
    }


def save_trace(trace_dir: Path, key: str, traces: dict[str, np.ndarray]) -> tuple[int, str]:
    """Write ``traces/<key>.npz`` atomically; return its size and SHA-256 for the record.

    Raises
    ------
    StorageError
        If it cannot be written; no temporary file is left.
    """
    # one temporary per process: two commands racing on one folder write the same key
    tmp = trace_dir / f".{key}.{os.getpid()}.tmp.npz"
    try:
        trace_dir.mkdir(parents=True, exist_ok=True)
        # uncompressed: the noisy float signals shrink only ~16 % under zlib, for ~20x the
        # write time; np.load reads both kinds
        np.savez(tmp, **traces)
        os.replace(tmp, trace_dir / f"{key}.npz")
        return trace_digest(trace_dir / f"{key}.npz")
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError):
            raise storage_error(trace_dir / f"{key}.npz", exc) from None
        raise


def execute(run_: Run, trace_dir: Path | None = None) -> dict[str, Any]:
    """Simulate one run and return its record (a flat dict: the runs.csv row)."""
    cfg = run_.scenario
    t_wall = time.perf_counter()
    row = base_row(run_)
    try:
        inputs = prepare(cfg, run_.ctrl, run_.noise_seed)
        trace_every = cfg.traces.every if trace_dir is not None else 0
        out = run(inputs, trace_every=trace_every)
        row["trace_every"] = trace_every
        finish_row(run_, row, inputs, out)
    except Exception as exc:  # a failing run is reported, never fatal to the sweep
        if interrupted(exc):  # Ctrl-C is not a failed run: nothing is recorded
            raise KeyboardInterrupt from exc
        failed_row(run_, row, exc)
    else:
        if trace_dir is not None and out.traces:
            traces = {**out.traces, **trace_settings(cfg.metrics.window_s, trace_every)}
            size, sha = save_trace(trace_dir, run_.key, traces)
            row.update(trace_bytes=size, trace_sha256=sha)
    row["wall_s"] = time.perf_counter() - t_wall
    row["noise_seed"] = str(run_.noise_seed)
    return row
