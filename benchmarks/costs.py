"""Costs outside the steady kernel, each measured in fresh processes (``fresh/*.py``).

* :func:`compile_times`: the JIT compile time of ``simulate`` and ``simulate_batch``,
  cold (empty ``NUMBA_CACHE_DIR``) and warm (that cache);
* :func:`peak_memory`: tracemalloc's and the process's peak memory of one run of the
  kernel, the pure-Python twin or solve_ivp;
* :func:`prepare_cost`: the wall time of ``simulation.prepare`` with BLAS threads as found
  and with ``OPENBLAS_NUM_THREADS=1``;
* :func:`run_overhead`: the per-run work outside the kernel (prepare, metrics, record)
  against the kernel, over every run of ``configs/sine_sweep.yaml``
  (``python benchmarks/costs.py [CONFIG] [--repeat N] [--profile N]``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import npmdm_cli

PROBES = Path(__file__).resolve().parent / "fresh"
LARGEST_PRESET = "dfmrac_un"


def _python_env(extra: dict[str, str]) -> dict[str, str]:
    """The environment of a probe: the package under test first on ``PYTHONPATH``."""
    env = dict(os.environ)
    root = str(Path(npmdm_cli.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.update(extra)
    return env


def run_probe(name: str, args: Sequence[str], extra_env: dict[str, str] | None = None) -> Any:
    """Run ``fresh/<name>.py ARGS`` in a fresh interpreter; its last stdout line as JSON."""
    proc = subprocess.run(
        [sys.executable, str(PROBES / f"{name}.py"), *args],
        env=_python_env(extra_env or {}),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


def compile_times(
    preset: str = LARGEST_PRESET, with_batch: bool = True, repeat: int = 1
) -> dict[str, Any]:
    """JIT compile time of ``kernel.simulate`` (and ``simulate_batch``) cold and warm.

    Cold: a new process with ``NUMBA_CACHE_DIR`` set to a fresh empty folder, so numba
    compiles ``simulate`` and its callees and writes the cache; warm: a second process with
    that cache. ``compile_s = first_run_s - steady_run_s``. Best of ``repeat`` pairs.
    """
    results: dict[str, dict[str, float]] = {}
    for _ in range(repeat):
        with tempfile.TemporaryDirectory(prefix="npmdm-numba-cache-") as cache:
            env = {"NUMBA_CACHE_DIR": cache}
            for kind in ("cold", "warm"):
                r = run_probe("compile_time", [preset, "1" if with_batch else "0"], env)
                r["compile_s"] = r["first_run_s"] - r["steady_run_s"]
                if with_batch:
                    r["batch_compile_s"] = r["batch_first_s"] - r["batch_steady_s"]
                old = results.get(kind)
                if old is None or r["compile_s"] < old["compile_s"]:
                    results[kind] = r
    return {"preset": preset, **results}


def peak_memory(
    method: str, preset: str = LARGEST_PRESET, duration_s: float = 0.2
) -> dict[str, Any]:
    """Peak memory of one run of ``method`` (kernel, python, solve_ivp) in a fresh process.

    ``traced_peak_mb``: tracemalloc's peak of Python and numpy allocations during
    ``prepare`` + the run (the run's own memory); ``maxrss_mb``: the process's peak resident
    set (interpreter, numpy/scipy/numba, LLVM if it compiled, plus the run);
    ``maxrss_before_mb`` the same just before the run.
    """
    r = run_probe("peak_memory", [method, preset, str(duration_s)])
    return {"method": method, "preset": preset, "duration_s": duration_s, **r}


def prepare_cost(preset: str = LARGEST_PRESET, n: int = 30) -> dict[str, Any]:
    """Mean and best wall time of ``simulation.prepare`` (2 s run), BLAS threads as found
    and with ``OPENBLAS_NUM_THREADS=1``, each in a fresh process.

    prepare() solves a CARE, a Lyapunov equation and a few 2x2-5x5 matrix exponentials;
    with OpenBLAS's default thread pool every tiny LAPACK call may wake (and on a busy
    machine wait for) the pool's threads.
    """
    out: dict[str, Any] = {"preset": preset, "n": n}
    for key, env in (("default", {}), ("openblas_1", {"OPENBLAS_NUM_THREADS": "1"})):
        out[key] = run_probe("prepare_cost", [preset, str(n)], env)
    out["blas_threads_env"] = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    return out


SWEEP = Path(__file__).resolve().parents[1] / "configs" / "sine_sweep.yaml"


def run_overhead(config: Path = SWEEP, repeat: int = 2, profile: int = 0) -> dict[str, Any]:
    """Per-run work outside the kernel over every run of ``config``, serial, in this process.

    For each run, as the serial executor does it (numba cache warm, one warm-up run first):
    ``prepare`` (design, reference, noise, filters: :func:`simulation.prepare`), ``kernel``
    (:func:`simulation.run`), ``metrics`` (window, Eq. 35-36, spectrum:
    :func:`rows.finish_row`), ``record`` (the JSON record, :func:`records.write_record`).
    Seconds summed over the sweep, best of ``repeat`` sweeps per stage; ``ratio`` =
    (prepare + metrics + record) / kernel. The same in CPU seconds of this thread
    (``time.thread_time``: the serial executor's stages run on it) under ``cpu``, with
    ``ratio_cpu``: on a loaded machine the wall time of a short stage grows with every
    preemption, its CPU time much less. ``profile > 0`` adds the ``profile`` costliest
    functions (cumulative, cProfile over the non-kernel stages of one more sweep).
    """
    import cProfile
    import io
    import pstats
    import time

    from npmdm_cli.study import rows
    from npmdm_cli.study.experiment import build_runs
    from npmdm_cli.study.records import write_record
    from npmdm_cli.study.simulation import prepare, run

    _, _, runs, _ = build_runs(config, None)
    run(prepare(runs[0].scenario, runs[0].ctrl, runs[0].noise_seed))  # compile / load cache
    load_before = os.getloadavg()
    best: dict[str, float] = {}
    best_cpu: dict[str, float] = {}
    prof = cProfile.Profile() if profile else None
    for rep in range(repeat + (1 if profile else 0)):
        profiling = prof is not None and rep == repeat
        tot = dict.fromkeys(("prepare", "kernel", "metrics", "record"), 0.0)
        tot_cpu = dict.fromkeys(tot, 0.0)
        with tempfile.TemporaryDirectory(prefix="npmdm-overhead-") as tmp:
            for r in runs:
                c0 = time.thread_time()
                t0 = time.perf_counter()
                if profiling:
                    prof.enable()
                inputs = prepare(r.scenario, r.ctrl, r.noise_seed)
                if profiling:
                    prof.disable()
                t1, c1 = time.perf_counter(), time.thread_time()
                out = run(inputs)
                t2, c2 = time.perf_counter(), time.thread_time()
                if profiling:
                    prof.enable()
                row = rows.finish_row(r, rows.base_row(r), inputs, out)
                t3, c3 = time.perf_counter(), time.thread_time()
                write_record(tmp, r.key, row)
                if profiling:
                    prof.disable()
                t4, c4 = time.perf_counter(), time.thread_time()
                for k, dt in zip(tot, (t1 - t0, t2 - t1, t3 - t2, t4 - t3), strict=True):
                    tot[k] += dt
                for k, dt in zip(tot, (c1 - c0, c2 - c1, c3 - c2, c4 - c3), strict=True):
                    tot_cpu[k] += dt
        if not profiling:
            best = {k: min(best.get(k, float("inf")), v) for k, v in tot.items()}
            best_cpu = {k: min(best_cpu.get(k, float("inf")), v) for k, v in tot_cpu.items()}
    outside = best["prepare"] + best["metrics"] + best["record"]
    outside_cpu = best_cpu["prepare"] + best_cpu["metrics"] + best_cpu["record"]
    result: dict[str, Any] = {
        "config": str(config.name),
        "n_runs": len(runs),
        **best,
        "outside": outside,
        "ratio": outside / best["kernel"],
        "cpu": {**best_cpu, "outside": outside_cpu},
        "ratio_cpu": outside_cpu / best_cpu["kernel"],
        "load_before": [round(x, 2) for x in load_before],
        "load_after": [round(x, 2) for x in os.getloadavg()],
    }
    if prof is not None:
        buf = io.StringIO()
        pstats.Stats(prof, stream=buf).sort_stats("cumulative").print_stats(profile)
        result["profile"] = buf.getvalue()
    return result


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="per-run work outside the kernel (sine_sweep)")
    ap.add_argument("config", nargs="?", type=Path, default=SWEEP)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--profile", type=int, default=0, help="print the N costliest functions")
    a = ap.parse_args()
    res = run_overhead(a.config, a.repeat, a.profile)
    print(res.pop("profile", ""))
    print(json.dumps(res, indent=2))
