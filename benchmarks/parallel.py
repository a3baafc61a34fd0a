"""Many runs on the machine's cores: numba threads vs processes vs serial.

:func:`batch_speedup` times ``n_runs`` kernel runs each way in one process;
:func:`batch_when_free` repeats it in fresh processes (``fresh/batch_speedup.py``) until
the shared machine offers enough parallelism for the figure to mean something.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from costs import run_probe
from numba import njit, prange

from npmdm_cli.bench import bench_config, best_of
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study.simulation import KernelInputs, batch_args, prepare, run


def batch_speedup_subprocess(repeat: int = 7, openblas_1: bool = True) -> dict[str, Any]:
    """:func:`batch_speedup` in a fresh process (with ``OPENBLAS_NUM_THREADS=1`` unless told)."""
    env = {"OPENBLAS_NUM_THREADS": "1"} if openblas_1 else {}
    return run_probe("batch_speedup", [str(repeat)], env)


def batch_when_free(
    repeat: int = 7, attempts: int = 6, wait_s: float = 10.0, free: float = 1.8
) -> dict[str, Any]:
    """:func:`batch_speedup_subprocess` until the machine offers ``free`` x parallelism.

    On a shared machine the second core is often busy; a speed-up measured then says
    nothing about the method. Tries up to ``attempts`` times (``wait_s`` apart) and keeps
    the attempt whose trivially parallel calibration loop saw the most parallelism.
    """
    best: dict[str, Any] | None = None
    seen = []
    for i in range(attempts):
        b = batch_speedup_subprocess(repeat)
        seen.append(round(b["ideal_speedup"], 2))
        if best is None or b["ideal_speedup"] > best["ideal_speedup"]:
            best = b
        if b["ideal_speedup"] >= free:
            break
        if i + 1 < attempts:
            time.sleep(wait_s)
    assert best is not None
    best["ideal_speedup_attempts"] = seen
    return best


def _pool_task(inputs: KernelInputs) -> np.ndarray:
    return run(inputs).e


def _pool_full_task(spec: tuple[ExperimentConfig, Any, int]) -> np.ndarray:
    """What a runner worker does before the metrics: prepare and run."""
    cfg, ctrl, seed = spec
    return run(prepare(cfg, ctrl, seed)).e


@njit(cache=True)
def _spin(n: int) -> float:
    s = 0.0
    for i in range(n):
        s += math.atan(s * 1e-9 + i * 1e-7)
    return s


@njit(cache=True, parallel=True)
def _spin_many(n: int, m: int) -> np.ndarray:
    out = np.zeros(m)
    for j in prange(m):
        out[j] = _spin(n)
    return out


def batch_speedup(
    n_runs: int = 8,
    duration_s: float = 2.0,
    jobs: int = 2,
    repeat: int = 7,
    presets: Sequence[str] = ("new_mrac", "dfmrac", "dfmrac_un", "mrac_un"),
) -> dict[str, Any]:
    """Wall time of ``n_runs`` kernel runs (presets cycled, one noise seed each).

    * ``serial``: ``simulation.run`` one after the other;
    * ``threads``: one ``kernel.simulate_batch`` call (numba ``prange``) on ``jobs`` threads,
      and on one thread (the overhead of the batch entry itself);
    * ``processes``: ``ProcessPoolExecutor(jobs)`` as ``runner._parallel`` uses it, the
      prepared inputs pickled to the workers and the error signals back. ``cold`` starts
      the pool (fork) per batch, as the runner does per sweep; ``warm`` reuses a started,
      warmed pool;
    * ``ideal``: a trivially parallel numba loop of about the same length on ``jobs``
      threads vs one: the parallelism the (shared) machine offered at that moment.

    The variants are timed in rounds (one of each per round), best of ``repeat`` rounds,
    so that all see the same load. Everything is the kernel only: ``prepare`` (design,
    filters, reference, noise) is timed apart (``prepare_s``, serial); the runner's workers
    do it in parallel.
    """
    from concurrent.futures import ProcessPoolExecutor

    import numba

    from npmdm_cli.engine.batch import simulate_batch

    cfg = bench_config(duration_s)
    ctrls = {c.label: c for c in cfg.controllers}
    specs = [(cfg, ctrls[presets[j % len(presets)]], 100 + j) for j in range(n_runs)]
    prepare(*specs[0])  # first-call costs (scipy imports) out of the timing
    t0 = time.perf_counter()
    inputs = [prepare(*sp) for sp in specs]
    prepare_s = time.perf_counter() - t0
    args = batch_args(inputs)
    serial_e = [run(i).e for i in inputs]  # warm-up
    threads = min(jobs, numba.config.NUMBA_NUM_THREADS)

    def pool_cold() -> list[np.ndarray]:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            return list(pool.map(_pool_task, inputs))

    def batch(nthreads: int) -> None:
        numba.set_num_threads(nthreads)
        simulate_batch(*args)

    def batch_full() -> None:
        numba.set_num_threads(threads)
        simulate_batch(*batch_args([prepare(*sp) for sp in specs]))

    def spin(nthreads: int) -> None:
        numba.set_num_threads(nthreads)
        _spin_many(spin_n, jobs * 4)

    old_threads = numba.get_num_threads()
    pool_e = pool_cold()  # fork before numba's thread pool exists
    batch(threads)
    # calibrate the spin loop to about the serial time of the runs
    _spin_many(10, jobs)
    spin_n = 100_000
    t_s = best_of(lambda: _spin(spin_n), 3)
    t_serial_est = best_of(lambda: [run(i) for i in inputs], 1)
    spin_n = max(10_000, int(spin_n * t_serial_est / (t_s * jobs * 4)))
    best: dict[str, float] = {}

    def timed(key: str, fn: Callable[[], Any]) -> None:
        c0 = time.process_time()
        t = time.perf_counter()
        fn()
        t = time.perf_counter() - t
        c = time.process_time() - c0
        if t < best.get(key, np.inf):
            best[key] = t
            best[key + "_cpu"] = c

    try:
        with ProcessPoolExecutor(max_workers=jobs) as warm_pool:
            list(warm_pool.map(_pool_task, inputs))  # start and warm the workers
            for _ in range(repeat):
                timed("serial", lambda: [run(i) for i in inputs])
                timed("threads", lambda: batch(threads))
                timed("threads_1", lambda: batch(1))
                timed("processes_warm", lambda: list(warm_pool.map(_pool_task, inputs)))
                timed("processes_cold", pool_cold)
                timed("prepare", lambda: [prepare(*sp) for sp in specs])
                timed("serial_full", lambda: [run(prepare(*sp)) for sp in specs])
                timed("threads_full", batch_full)
                timed("processes_full", lambda: list(warm_pool.map(_pool_full_task, specs)))
                timed("spin_1", lambda: spin(1))
                timed("spin_n", lambda: spin(threads))
    finally:
        numba.set_num_threads(old_threads)
    simulate_batch(*args)
    same = all(
        np.array_equal(args[1][j, : inputs[j].n_steps], serial_e[j], equal_nan=True)
        and np.array_equal(pool_e[j], serial_e[j], equal_nan=True)
        for j in range(n_runs)
    )
    return {
        "n_runs": n_runs,
        "duration_s": duration_s,
        "jobs": jobs,
        "threads": threads,
        "presets": list(presets),
        "samples": sum(i.n_steps for i in inputs),
        "prepare_s": best["prepare"],
        "prepare_first_pass_s": prepare_s,
        "openblas_num_threads": os.environ.get("OPENBLAS_NUM_THREADS", "default"),
        "serial_s": best["serial"],
        "serial_cpu_s": best["serial_cpu"],
        "threads_s": best["threads"],
        "threads_cpu_s": best["threads_cpu"],
        "threads_1_s": best["threads_1"],
        "processes_cold_s": best["processes_cold"],
        "processes_warm_s": best["processes_warm"],
        "speedup_threads": best["serial"] / best["threads"],
        "speedup_processes_cold": best["serial"] / best["processes_cold"],
        "speedup_processes_warm": best["serial"] / best["processes_warm"],
        "ideal_speedup": best["spin_1"] / best["spin_n"],
        "serial_full_s": best["serial_full"],
        "threads_full_s": best["threads_full"],
        "processes_full_s": best["processes_full"],
        "speedup_threads_full": best["serial_full"] / best["threads_full"],
        "speedup_processes_full": best["serial_full"] / best["processes_full"],
        "identical_results": bool(same),
        "cpu_count": os.cpu_count(),
    }
