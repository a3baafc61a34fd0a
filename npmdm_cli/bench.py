"""Speed of the compiled kernel against two baselines, per controller preset (cf. Figure 58).

Workload (:data:`WORKLOAD`): a noisy 100 nm, 0.5 Hz sine (sensor noise std 1 nm), the
Table-10 plant with the atan sign, the classical DOB, PI-SFC with feed-forward, Ts = 0.1 ms,
one controller preset at a time. For each preset :func:`bench` measures

* the kernel (``simulation.prepare`` once, then ``simulation.run``), best of ``repeat``;
* the plant alone (``plant.simulate_open_loop``: the same RK4 substeps driven by the
  kernel's own input sequence ``u[k]``, so that the friction sees the same velocities). The
  controller's own cost per sample is ``kernel - plant-only``: sensor, differentiator,
  PI-SFC + feed-forward, DOB, adaptive law, reference model, error output and the
  per-sample divergence checks. ``adaptive`` is ``kernel(preset) - kernel(pi_sfc)``;
* the pure-Python twin of the kernel (``benchmarks/python_loop.py``, same arithmetic);
* ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, max_step Ts) on the continuous-time
  closed loop (``benchmarks/solve_ivp_loop.py``); its speed is counted in controller-sample
  equivalents of simulated time.

The baselines are slow, so they run on shorter simulated times and are scaled per sample.
They are not part of the package: they are loaded from the ``benchmarks/`` folder of a
checkout (``--baselines``, ``$NPMDM_BENCHMARKS_DIR``, next to the package, or the current
directory); without it the ratios are ``None``.

:func:`compile_times`, :func:`peak_memory` and :func:`batch_speedup` (``npmdm bench
--full``, ``benchmarks/run_all.py``) measure the JIT compile time in fresh processes, the
peak memory of each method and the parallel speed-up of many runs.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numba import njit, prange

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.engine.inputs import run_record
from npmdm_cli.study.simulation import KernelInputs, batch_args, prepare, run

WORKLOAD = (
    "noisy 100 nm 0.5 Hz sine (noise std 1 nm), Table-10 plant (atan sign), classical DOB, "
    "PI-SFC + feed-forward, Ts = 0.1 ms"
)
LARGEST_PRESET = "dfmrac_un"


def bench_config(duration_s: float = 2.0) -> ExperimentConfig:
    return ExperimentConfig(
        duration_s=duration_s,
        sensor={"noise_std_m": 1e-9},
        dob={"kind": "classical"},
        controllers=list(PRESETS),
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )


# ----- baselines (loaded from the checkout) -----------------------------------------------


def find_baselines_dir(directory: str | Path | None = None) -> Path | None:
    """The ``benchmarks/`` folder holding ``python_loop.py`` and ``solve_ivp_loop.py``."""
    candidates = [directory, os.environ.get("NPMDM_BENCHMARKS_DIR")]
    candidates += [Path(__file__).resolve().parent.parent / "benchmarks", Path.cwd() / "benchmarks"]
    for c in candidates:
        if (
            c
            and (Path(c) / "python_loop.py").is_file()
            and (Path(c) / "solve_ivp_loop.py").is_file()
        ):
            return Path(c).resolve()
    if directory is not None:
        raise FileNotFoundError(f"no python_loop.py and solve_ivp_loop.py in {directory}")
    return None


def _load(path: Path, name: str) -> ModuleType:
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # dataclasses need the module registered
    spec.loader.exec_module(mod)
    return mod


def load_baselines(directory: str | Path | None = None) -> tuple[ModuleType, ModuleType] | None:
    """``(python_loop, solve_ivp_loop)`` modules from the checkout, or None."""
    d = find_baselines_dir(directory)
    if d is None:
        return None
    return (
        _load(d / "python_loop.py", "npmdm_bench_python_loop"),
        _load(d / "solve_ivp_loop.py", "npmdm_bench_solve_ivp_loop"),
    )


# ----- timing -----------------------------------------------------------------------------


def _best_of(fn: Callable[[], Any], repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def time_kernel(inputs: KernelInputs, repeat: int = 5) -> tuple[float, float]:
    """Best wall times (s) of the kernel and of the plant alone on the kernel's ``u[k]``.

    The two are timed alternately so that both see the same machine load.
    """
    from npmdm_cli.models.plant import simulate_open_loop

    out = run(inputs, trace_every=1)  # warm-up (JIT compile or cache load) and u[k]
    u = np.ascontiguousarray(out.traces["u"])
    plant = inputs.kernel.plant
    x0, pp, ts, sub = plant.x0, plant.pp, float(inputs.kernel.run["ts"]), inputs.substeps
    simulate_open_loop(x0, u, pp, ts, sub)
    best_k = best_p = np.inf
    for _ in range(repeat):
        best_k = min(best_k, _best_of(lambda: run(inputs), 1))
        best_p = min(best_p, _best_of(lambda: simulate_open_loop(x0, u, pp, ts, sub), 1))
    return float(best_k), float(best_p)


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


def bench(
    duration_s: float = 0.5,
    repeat: int = 15,
    python_duration_s: float = 0.02,
    ivp_duration_s: float = 0.01,
    baseline_repeat: int = 2,
    baselines: str | Path | None | bool = None,
    presets: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """One row per preset (see the module doc); ``baselines=False`` skips the baselines.

    Speeds are controller samples per second (``steps_per_s``) and ns per sample
    (``ns_per_step``); ``substeps_per_s`` counts the plant's RK4 substeps.
    """
    cfg = bench_config(max(duration_s, python_duration_s, ivp_duration_s))
    mods = None if baselines is False else load_baselines(baselines or None)
    n_kernel = int(round(duration_s / cfg.sample_time_s))
    names = list(presets) if presets is not None else [c.label for c in cfg.controllers]
    if "pi_sfc" not in names:
        names = ["pi_sfc", *names]  # the reference of the adaptive share
    rows: list[dict[str, Any]] = []
    for name in names:
        ctrl = next(c for c in cfg.controllers if c.label == name)
        full = prepare(cfg, ctrl, 1)
        inputs = _truncate(full, n_kernel)
        t_kernel, t_plant = time_kernel(inputs, repeat)
        n, sub = inputs.n_steps, inputs.substeps
        ns = t_kernel / n * 1e9
        plant_ns = t_plant / n * 1e9
        row: dict[str, Any] = {
            "controller": name,
            "law": ctrl.law_features_gains()[0],
            "n_features": inputs.n_features,
            "substeps": sub,
            "samples": n,
            "steps_per_s": n / t_kernel,
            "substeps_per_s": n * sub / t_kernel,
            "ns_per_step": ns,
            "plant_ns_per_step": plant_ns,
            "controller_ns_per_step": ns - plant_ns,
            "adaptive_ns_per_step": None,  # set below, against the PI-SFC row
            "real_time_factor": n * cfg.sample_time_s / t_kernel,
            "python_samples": None,
            "python_steps_per_s": None,
            "ratio_vs_python": None,
            "ivp_samples": None,
            "ivp_steps_per_s": None,
            "ivp_solver_steps_per_sample": None,
            "ivp_nfev_per_sample": None,
            "ivp_model": None,
            "ratio_vs_solve_ivp": None,
        }
        if mods is not None and (presets is None or name in presets):
            row.update(
                _baselines(mods, cfg, full, python_duration_s, ivp_duration_s, baseline_repeat)
            )
            row["ratio_vs_python"] = _ratio(row["steps_per_s"], row["python_steps_per_s"])
            row["ratio_vs_solve_ivp"] = _ratio(row["steps_per_s"], row["ivp_steps_per_s"])
        rows.append(row)
    pi_ns = rows[[r["controller"] for r in rows].index("pi_sfc")]["ns_per_step"]
    for r in rows:
        r["adaptive_ns_per_step"] = r["ns_per_step"] - pi_ns
    if presets is not None and "pi_sfc" not in presets:
        rows = rows[1:]
    return rows


def _truncate(inputs: KernelInputs, n: int) -> KernelInputs:
    """The first ``n`` samples of a prepared run (same design, filters and noise)."""
    from dataclasses import replace

    k = inputs.kernel
    signals = type(k.signals)(*(np.ascontiguousarray(a[:n]) for a in k.signals))
    run = run_record(k.run, n_steps=signals.r.shape[0])  # a copy
    return replace(inputs, kernel=k._replace(run=run, signals=signals))


def _baselines(
    mods: tuple[ModuleType, ModuleType],
    cfg: ExperimentConfig,
    inputs: KernelInputs,
    python_duration_s: float,
    ivp_duration_s: float,
    repeat: int,
) -> dict[str, Any]:
    pl, iv = mods
    n_py = int(round(python_duration_s / cfg.sample_time_s))
    py_in = _truncate(inputs, n_py)
    t_py = _best_of(lambda: pl.run(py_in), repeat)
    n_iv = int(round(ivp_duration_s / cfg.sample_time_s))
    iv_in = _truncate(inputs, n_iv)
    atol = iv.pilot_atol(cfg, iv_in, ivp_duration_s)
    best = None
    for _ in range(repeat):
        res = iv.simulate(cfg, iv_in, ivp_duration_s, atol=atol)
        if best is None or res.wall_s < best.wall_s:
            best = res
    assert best is not None
    return {
        "python_samples": n_py,
        "python_steps_per_s": n_py / t_py,
        "ivp_samples": best.samples,
        "ivp_steps_per_s": best.samples / best.wall_s,
        "ivp_solver_steps_per_sample": best.n_steps / best.samples,
        "ivp_nfev_per_sample": best.nfev / best.samples,
        "ivp_model": best.model,
        "ivp_success": best.success,
    }


# ----- JIT compile time and memory, in fresh processes ------------------------------------

_COMPILE_SCRIPT = r"""
import json, sys, time
t0 = time.perf_counter()
import numba  # noqa: F401
t1 = time.perf_counter()
from npmdm_cli.engine.batch import simulate_batch
from npmdm_cli.study import simulation
from npmdm_cli.bench import batch_args, bench_config
t2 = time.perf_counter()
cfg = bench_config(0.05)
ctrl = next(c for c in cfg.controllers if c.label == sys.argv[1])
inp = simulation.prepare(cfg, ctrl, 1)
t3 = time.perf_counter()
simulation.run(inp)
t4 = time.perf_counter()
simulation.run(inp)
t5 = time.perf_counter()
out = {"import_numba_s": t1 - t0, "import_package_s": t2 - t1, "first_run_s": t4 - t3,
       "steady_run_s": t5 - t4}
if sys.argv[2] == "1":
    args = batch_args([inp, inp])
    t6 = time.perf_counter()
    simulate_batch(*args)
    t7 = time.perf_counter()
    simulate_batch(*args)
    t8 = time.perf_counter()
    out.update(batch_first_s=t7 - t6, batch_steady_s=t8 - t7)
print(json.dumps(out))
"""


def _python_env(extra: dict[str, str]) -> dict[str, str]:
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.update(extra)
    return env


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
            env = _python_env({"NUMBA_CACHE_DIR": cache})
            for kind in ("cold", "warm"):
                proc = subprocess.run(
                    [sys.executable, "-c", _COMPILE_SCRIPT, preset, "1" if with_batch else "0"],
                    env=env,
                    capture_output=True,
                    text=True,
                    check=True,
                )
                r = json.loads(proc.stdout.strip().splitlines()[-1])
                r["compile_s"] = r["first_run_s"] - r["steady_run_s"]
                if with_batch:
                    r["batch_compile_s"] = r["batch_first_s"] - r["batch_steady_s"]
                old = results.get(kind)
                if old is None or r["compile_s"] < old["compile_s"]:
                    results[kind] = r
    return {"preset": preset, **results}


_MEMORY_SCRIPT = r"""
import json, resource, sys, time, tracemalloc
from npmdm_cli.study import simulation
from npmdm_cli.bench import bench_config, load_baselines, _truncate
method, preset, duration, bdir = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
cfg = bench_config(duration)
ctrl = next(c for c in cfg.controllers if c.label == preset)
def maxrss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
if method == "kernel":
    simulation.run(_truncate(simulation.prepare(cfg, ctrl, 1), 10))  # JIT load / compile
    go = lambda inp: simulation.run(inp)
elif method == "python":
    pl, _ = load_baselines(bdir)
    go = lambda inp: pl.run(inp)
else:
    _, iv = load_baselines(bdir)
    inp0 = simulation.prepare(cfg, ctrl, 1)
    atol = iv.pilot_atol(cfg, inp0, duration)
    go = lambda inp: iv.simulate(cfg, inp, duration, atol=atol)
rss0 = maxrss_mb()
tracemalloc.start()
inp = simulation.prepare(cfg, ctrl, 1)
go(inp)
cur, peak = tracemalloc.get_traced_memory()
tracemalloc.stop()
print(json.dumps({"maxrss_before_mb": rss0, "maxrss_mb": maxrss_mb(),
                  "traced_peak_mb": peak / 2**20}))
"""


def peak_memory(
    method: str,
    preset: str = LARGEST_PRESET,
    duration_s: float = 0.2,
    baselines: str | Path | None = None,
) -> dict[str, Any]:
    """Peak memory of one run of ``method`` (kernel, python, solve_ivp) in a fresh process.

    ``traced_peak_mb``: tracemalloc's peak of Python and numpy allocations during
    ``prepare`` + the run (the run's own memory); ``maxrss_mb``: the process's peak resident
    set (interpreter, numpy/scipy/numba, LLVM if it compiled, plus the run);
    ``maxrss_before_mb`` the same just before the run.
    """
    bdir = str(find_baselines_dir(baselines) or "")
    proc = subprocess.run(
        [sys.executable, "-c", _MEMORY_SCRIPT, method, preset, str(duration_s), bdir],
        env=_python_env({}),
        capture_output=True,
        text=True,
        check=True,
    )
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"method": method, "preset": preset, "duration_s": duration_s, **r}


def _json_subprocess(code: str, args: Sequence[str], extra_env: dict[str, str]) -> Any:
    proc = subprocess.run(
        [sys.executable, "-c", code, *args],
        env=_python_env(extra_env),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


_PREPARE_SCRIPT = r"""
import json, sys, time
from npmdm_cli.bench import bench_config
from npmdm_cli.study.simulation import prepare
cfg = bench_config(2.0)
ctrl = next(c for c in cfg.controllers if c.label == sys.argv[1])
n = int(sys.argv[2])
prepare(cfg, ctrl, 0)
ts = []
for i in range(n):
    t0 = time.perf_counter()
    prepare(cfg, ctrl, i)
    ts.append(time.perf_counter() - t0)
print(json.dumps({"mean_s": sum(ts) / n, "best_s": min(ts)}))
"""


def prepare_cost(preset: str = LARGEST_PRESET, n: int = 30) -> dict[str, Any]:
    """Mean and best wall time of ``simulation.prepare`` (2 s run), BLAS threads as found
    and with ``OPENBLAS_NUM_THREADS=1``, each in a fresh process.

    prepare() solves a CARE, a Lyapunov equation and a few 2x2-5x5 matrix exponentials;
    with OpenBLAS's default thread pool every tiny LAPACK call may wake (and on a busy
    machine wait for) the pool's threads.
    """
    out: dict[str, Any] = {"preset": preset, "n": n}
    for key, env in (("default", {}), ("openblas_1", {"OPENBLAS_NUM_THREADS": "1"})):
        out[key] = _json_subprocess(_PREPARE_SCRIPT, [preset, str(n)], env)
    out["blas_threads_env"] = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    return out


_BATCH_SCRIPT = r"""
import json, sys
from npmdm_cli.bench import batch_speedup
print(json.dumps(batch_speedup(repeat=int(sys.argv[1]))))
"""


def batch_speedup_subprocess(repeat: int = 7, openblas_1: bool = True) -> dict[str, Any]:
    """:func:`batch_speedup` in a fresh process (with ``OPENBLAS_NUM_THREADS=1`` unless told)."""
    env = {"OPENBLAS_NUM_THREADS": "1"} if openblas_1 else {}
    return _json_subprocess(_BATCH_SCRIPT, [str(repeat)], env)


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


# ----- many runs: numba threads vs processes vs serial ------------------------------------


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
    t_s = _best_of(lambda: _spin(spin_n), 3)
    t_serial_est = _best_of(lambda: [run(i) for i in inputs], 1)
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


# ----- reports ---------------------------------------------------------------------------

TARGETS = {
    "ratio_vs_python": 10.0,  # kernel >= 10x the Python loop, every preset
    "ratio_vs_solve_ivp": 300.0,  # kernel >= 300x solve_ivp, every preset
    "controller_ns_largest": 100.0,  # controller <= 100 ns/sample for dfmrac_un
    "batch_speedup": 1.7,  # 8 runs on 2 cores
}


def _settings(duration_s, repeat, python_duration_s, ivp_duration_s, baseline_repeat):
    return {
        "kernel_duration_s": duration_s,
        "repeat": repeat,
        "python_duration_s": python_duration_s,
        "ivp_duration_s": ivp_duration_s,
        "baseline_repeat": baseline_repeat,
    }


def short_report(
    rows: list[dict[str, Any]],
    duration_s: float,
    repeat: int,
    python_duration_s: float,
    ivp_duration_s: float,
    baseline_repeat: int = 2,
) -> dict[str, Any]:
    """The report of :func:`bench` alone (no compile, memory or batch sections)."""
    return {
        "workload": WORKLOAD,
        "settings": _settings(
            duration_s, repeat, python_duration_s, ivp_duration_s, baseline_repeat
        ),  # fmt: skip
        "rows": rows,
        "cpu_count": os.cpu_count(),
        "load_average": list(os.getloadavg()),
    }


def full_report(
    duration_s: float = 2.0,
    repeat: int = 9,
    python_duration_s: float = 0.2,
    ivp_duration_s: float = 0.05,
    baseline_repeat: int = 3,
    baselines: str | Path | None | bool = None,
    presets: Sequence[str] | None = None,
    batch_repeat: int = 7,
) -> dict[str, Any]:
    """Everything: per-preset rows, compile times, peak memory, batch speed-up."""
    rows = bench(
        duration_s, repeat, python_duration_s, ivp_duration_s, baseline_repeat, baselines, presets
    )
    rep = short_report(rows, duration_s, repeat, python_duration_s, ivp_duration_s,
                       baseline_repeat)  # fmt: skip
    bdir = None if baselines is False else find_baselines_dir(baselines or None)
    methods = ("kernel", "python", "solve_ivp") if bdir is not None else ("kernel",)
    memory = [peak_memory(m, LARGEST_PRESET, 0.2, bdir) for m in methods]
    memory.append(peak_memory("kernel", LARGEST_PRESET, 20.0, bdir))
    rep["compile"] = compile_times(LARGEST_PRESET, with_batch=True, repeat=2)
    rep["memory"] = memory
    rep["batch"] = batch_when_free(batch_repeat)
    rep["prepare"] = prepare_cost()
    rep["load_average"] = list(os.getloadavg())
    return rep


def target_lines(report: dict[str, Any]) -> list[str]:
    """One line per target: measured value, target, met or missed."""
    rows = report["rows"]
    out = []

    def line(name: str, value: float | None, target: float, ge: bool, unit: str = "") -> None:
        if value is None:
            out.append(f"{name}: not measured")
            return
        ok = value >= target if ge else value <= target
        rel = ">=" if ge else "<="
        verdict = "met" if ok else "MISSED"
        out.append(f"{name}: {value:.3g}{unit} (target {rel} {target:g}{unit}): {verdict}")

    for key, label in (("ratio_vs_python", "kernel / Python loop, worst preset"),
                       ("ratio_vs_solve_ivp", "kernel / solve_ivp, worst preset")):  # fmt: skip
        vals = [r[key] for r in rows if r.get(key) is not None]
        worst = min(vals) if vals else None
        who = next((r["controller"] for r in rows if r.get(key) == worst), "")
        line(f"{label} ({who})" if who else label, worst, TARGETS[key], True, "x")
    big = next((r for r in rows if r["controller"] == LARGEST_PRESET), None)
    line(
        f"controller cost, {LARGEST_PRESET}",
        big["controller_ns_per_step"] if big else None,
        TARGETS["controller_ns_largest"],
        False,
        " ns/sample",
    )
    b = report.get("batch")
    if b:
        for key, label in (("speedup_threads", "simulate_batch threads"),
                           ("speedup_processes_warm", "process pool (warm)"),
                           ("speedup_processes_cold", "process pool (started per batch)"),
                           ("speedup_threads_full", "prepare + simulate_batch threads"),
                           ("speedup_processes_full", "process pool doing prepare + run")):  # fmt: skip
            line(f"batch speed-up, {label}", b[key], TARGETS["batch_speedup"], True, "x")
    return out


def _extra_lines(report: dict[str, Any], md: bool) -> list[str]:
    h = "### " if md else ""
    lines: list[str] = []
    c = report.get("compile")
    if c:
        lines += ["", f"{h}JIT compile time ({c['preset']}, fresh processes)", ""]
        for kind in ("cold", "warm"):
            r = c[kind]
            lines.append(
                f"{'- ' if md else ''}{kind}: simulate {r['compile_s']:.2f} s, "
                f"simulate_batch {r.get('batch_compile_s', float('nan')):.2f} s "
                f"(import numba {r['import_numba_s']:.2f} s, npmdm_cli {r['import_package_s']:.2f} s)"
            )
        lines.append(
            f"{'- ' if md else ''}cold = fresh NUMBA_CACHE_DIR (compile and write the cache), "
            "warm = second process on that cache; compile = first run - second run"
        )
    mem = report.get("memory")
    if mem:
        lines += ["", f"{h}Peak memory ({mem[0]['preset']}, one run in a fresh process)", ""]
        if md:
            lines += [
                "| method | simulated s | tracemalloc peak (MiB) | maxrss before run (MiB) "
                "| maxrss (MiB) |",
                "|---|---:|---:|---:|---:|",
            ]
        for m in mem:
            cells = [
                m["method"],
                f"{m['duration_s']:g}",
                f"{m['traced_peak_mb']:.2f}",
                f"{m['maxrss_before_mb']:.0f}",
                f"{m['maxrss_mb']:.0f}",
            ]
            if md:
                lines.append("| " + " | ".join(cells) + " |")
            else:
                lines.append(
                    f"{cells[0]:<10} {cells[1]:>5} s: traced peak {cells[2]} MiB, "
                    f"maxrss {cells[3]} -> {cells[4]} MiB"
                )
    b = report.get("batch")
    if b:
        pre = "- " if md else ""
        lines += [
            "",
            f"{h}{b['n_runs']} runs of {b['duration_s']:g} s on {b['jobs']} workers "
            f"({', '.join(b['presets'])}; {b['cpu_count']} CPUs)",
            "",
            f"{pre}serial simulation.run: {b['serial_s'] * 1e3:.1f} ms "
            f"(CPU {b['serial_cpu_s'] * 1e3:.1f} ms)",
            f"{pre}simulate_batch, {b['threads']} numba threads: {b['threads_s'] * 1e3:.1f} ms "
            f"(CPU {b['threads_cpu_s'] * 1e3:.1f} ms), speed-up {b['speedup_threads']:.2f}x; "
            f"1 thread: {b['threads_1_s'] * 1e3:.1f} ms",
            f"{pre}ProcessPoolExecutor({b['jobs']}), pool started per batch: "
            f"{b['processes_cold_s'] * 1e3:.1f} ms, speed-up {b['speedup_processes_cold']:.2f}x",
            f"{pre}ProcessPoolExecutor({b['jobs']}), warm pool: {b['processes_warm_s'] * 1e3:.1f} ms, "
            f"speed-up {b['speedup_processes_warm']:.2f}x",
            f"{pre}with prepare() in the loop (what the runner does per run): serial "
            f"{b['serial_full_s'] * 1e3:.1f} ms; prepare serial + simulate_batch "
            f"{b['threads_full_s'] * 1e3:.1f} ms ({b['speedup_threads_full']:.2f}x); warm "
            f"process pool doing prepare + run {b['processes_full_s'] * 1e3:.1f} ms "
            f"({b['speedup_processes_full']:.2f}x)",
            f"{pre}machine's parallelism at the time (trivially parallel numba loop, "
            f"{b['jobs']} threads vs 1): {b['ideal_speedup']:.2f}x"
            + (
                f" (attempts: {', '.join(f'{x:.2f}x' for x in b['ideal_speedup_attempts'])})"
                if b.get("ideal_speedup_attempts")
                else ""
            ),
            f"{pre}prepare() of the {b['n_runs']} runs (serial, not in the kernel-only times): "
            f"{b['prepare_s'] * 1e3:.0f} ms (OPENBLAS_NUM_THREADS={b['openblas_num_threads']}); "
            f"results identical to serial: {b['identical_results']}",
        ]
    pc = report.get("prepare")
    if pc:
        pre = "- " if md else ""
        lines += [
            "",
            f"{h}simulation.prepare() ({pc['preset']}, 2 s run, {pc['n']} calls, fresh processes)",
            "",
            f"{pre}OpenBLAS threads as found: mean {pc['default']['mean_s'] * 1e3:.1f} ms, "
            f"best {pc['default']['best_s'] * 1e3:.1f} ms",
            f"{pre}OPENBLAS_NUM_THREADS=1: mean {pc['openblas_1']['mean_s'] * 1e3:.1f} ms, "
            f"best {pc['openblas_1']['best_s'] * 1e3:.1f} ms",
        ]
    return lines


def _notes(report: dict[str, Any]) -> list[str]:
    s = report["settings"]
    return [
        f"Workload: {report['workload']}.",
        f"Kernel: {s['kernel_duration_s']:g} s of simulated time per run, best of {s['repeat']}. "
        f"Python loop on {s['python_duration_s']:g} s and solve_ivp on {s['ivp_duration_s']:g} s "
        f"of simulated time (best of {s['baseline_repeat']}), scaled per controller sample.",
        "plant ns: plant.simulate_open_loop (same RK4 substeps, driven by the kernel's u[k]); "
        "controller ns = kernel - plant ns (sensor, differentiator, PI-SFC+FF, DOB, adaptive "
        "law, reference model, outputs, checks); adaptive ns = kernel - kernel(pi_sfc).",
        "solve_ivp: RK45, rtol 1e-8, atol 1e-8 x each state's peak, max_step Ts, on the "
        "continuous-time loop; samples/s = simulated time / Ts per wall second. Derivative-free "
        "laws are delay equations, not ODEs: those rows integrate PI-SFC+FF+DOB only.",
        f"Machine: {report['cpu_count']} CPUs, load average "
        f"{', '.join(f'{x:.2f}' for x in report['load_average'])} (shared; timings are best-of).",
    ]


def report_text(report: dict[str, Any]) -> str:
    lines = table_lines(report["rows"]) + [""] + _notes(report)
    lines += _extra_lines(report, md=False)
    lines += ["", "Targets:"] + target_lines(report)
    return "\n".join(lines)


def report_markdown(report: dict[str, Any]) -> str:
    lines = ["# npmdm kernel benchmark", "", "## Per preset", ""]
    lines += table_lines(report["rows"], markdown=True) + [""]
    lines += ["- " + n for n in _notes(report)]
    if any(k in report for k in ("compile", "memory", "batch")):
        lines += ["", "## Compile time, memory, parallel runs"]
        lines += _extra_lines(report, md=True)
    lines += ["", "## Targets", ""] + ["- " + t for t in target_lines(report)]
    return "\n".join(lines) + "\n"


def _f(x: Any, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def table_lines(rows: Sequence[dict[str, Any]], markdown: bool = False) -> list[str]:
    """The per-preset table, as aligned text or as a Markdown table."""
    head = [
        "controller", "kernel samples/s", "RK4 substeps/s", "ns/sample", "plant ns",
        "controller ns", "adaptive ns", "python samples/s", "x python", "solve_ivp samples/s",
        "x solve_ivp", "RHS evals/sample", "solve_ivp model",
    ]  # fmt: skip
    body = [
        [
            r["controller"],
            _f(r["steps_per_s"], ".3g"),
            _f(r["substeps_per_s"], ".3g"),
            _f(r["ns_per_step"], ".0f"),
            _f(r["plant_ns_per_step"], ".0f"),
            _f(r["controller_ns_per_step"], ".0f"),
            _f(r["adaptive_ns_per_step"], ".0f"),
            _f(r["python_steps_per_s"], ".3g"),
            _f(r["ratio_vs_python"], ".1f"),
            _f(r["ivp_steps_per_s"], ".3g"),
            _f(r["ratio_vs_solve_ivp"], ".0f"),
            _f(r["ivp_nfev_per_sample"], ".0f"),
            r["ivp_model"] or "-",
        ]
        for r in rows
    ]
    if markdown:
        lines = [
            "| " + " | ".join(head) + " |",
            "|" + "|".join(["---"] + ["---:"] * 11 + ["---"]) + "|",
        ]
        return lines + ["| " + " | ".join(b) + " |" for b in body]
    short = [
        h.replace(" samples/s", "/s")
        .replace("solve_ivp", "ivp")
        .replace(" evals/sample", "/sample")
        for h in head[:-1]
    ]
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(short)]
    fmt_row = lambda cells: "  ".join(  # noqa: E731
        c.ljust(w) if i == 0 else c.rjust(w)
        for i, (c, w) in enumerate(zip(cells, widths, strict=True))
    )
    return [fmt_row(short)] + [fmt_row(b[:-1]) for b in body]
