"""``npmdm bench``: speed of the compiled kernel per controller preset (cf. Figure 58).

Workload (:data:`WORKLOAD`, :func:`bench_config`): a noisy 100 nm, 0.5 Hz sine (sensor
noise std 1 nm), the Table-10 plant with the atan sign, the classical DOB, PI-SFC with
feed-forward, Ts = 0.1 ms, one controller preset at a time. :func:`kernel_rows` times the
kernel (``simulation.prepare`` once, then ``simulation.run``, best of ``repeat``).

The baselines need a source checkout, which the installed package does not ship: the
pure-Python twin of the kernel and the ``scipy.integrate.solve_ivp`` loop are the tests'
references (``tests/reference/``); the plant-only cost, JIT compile time, memory and batch
speed-up are the benchmark suite (``benchmarks/``, ``benchmarks/run_all.py``).
:func:`find_benchmarks` locates the suite so that ``npmdm bench --full`` can delegate to
``benchmarks/speed.py``.
"""

from __future__ import annotations

import importlib.util
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.engine.inputs import run_record
from npmdm_cli.study.simulation import KernelInputs, prepare, run

WORKLOAD = (
    "noisy 100 nm 0.5 Hz sine (noise std 1 nm), Table-10 plant (atan sign), classical DOB, "
    "PI-SFC + feed-forward, Ts = 0.1 ms"
)
NO_SUITE = (
    "baselines (pure-Python twin, solve_ivp) need a source checkout of npmdm "
    "(benchmarks/ and tests/reference/): run from its root or pass --benchmarks DIR"
)
#: The suite's entry point in ``benchmarks/`` and the references it times, relative to
#: the checkout's root.
SUITE_FILE = "speed.py"
REFERENCE_FILES = (
    "tests/reference/python_loop.py",
    "tests/reference/python_parts.py",
    "tests/reference/solve_ivp_loop.py",
    "tests/reference/solve_ivp_laws.py",
)


def bench_config(duration_s: float = 2.0) -> ExperimentConfig:
    """The benchmark workload with every preset as a controller."""
    return ExperimentConfig(
        duration_s=duration_s,
        sensor={"noise_std_m": 1e-9},
        dob={"kind": "classical"},
        controllers=list(PRESETS),
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )


def truncate(inputs: KernelInputs, n: int) -> KernelInputs:
    """The first ``n`` samples of a prepared run (same design, filters and noise)."""
    k = inputs.kernel
    signals = type(k.signals)(*(np.ascontiguousarray(a[:n]) for a in k.signals))
    # a copy: np.array(record) would share the source run's memory
    record = run_record(k.run, n_steps=signals.r.shape[0])
    return replace(inputs, kernel=k._replace(run=record, signals=signals))


def best_of(fn: Callable[[], Any], repeat: int) -> float:
    """Best wall time (s) of ``repeat`` calls of ``fn``."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def kernel_rows(
    duration_s: float = 0.5, repeat: int = 15, presets: Sequence[str] | None = None
) -> list[dict[str, Any]]:
    """One row per preset: samples/s, RK4 substeps/s, ns per sample, real-time factor."""
    cfg = bench_config(duration_s)
    names = list(presets) if presets else [c.label for c in cfg.controllers]
    rows = []
    for name in names:
        ctrl = next(c for c in cfg.controllers if c.label == name)
        inputs = prepare(cfg, ctrl, 1)
        run(inputs)  # warm-up: JIT compile or cache load
        t = best_of(lambda: run(inputs), repeat)  # noqa: B023 - called at once
        n, sub = inputs.n_steps, inputs.substeps
        rows.append(
            {
                "controller": name,
                "law": ctrl.law_features_gains()[0],
                "n_features": inputs.n_features,
                "substeps": sub,
                "samples": n,
                "steps_per_s": n / t,
                "substeps_per_s": n * sub / t,
                "ns_per_step": t / n * 1e9,
                "real_time_factor": n * cfg.sample_time_s / t,
            }
        )
    return rows


def kernel_table(rows: Sequence[dict[str, Any]]) -> str:
    """The kernel rows as an aligned text table."""
    head = ("controller", "law", "features", "samples/s", "RK4 substeps/s", "ns/sample",
            "x real time")  # fmt: skip
    body = [
        (r["controller"], r["law"], str(r["n_features"]), f"{r['steps_per_s']:.3g}",
         f"{r['substeps_per_s']:.3g}", f"{r['ns_per_step']:.0f}", f"{r['real_time_factor']:.0f}")
        for r in rows
    ]  # fmt: skip
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(head)]
    cell = lambda i, c: c.ljust(widths[i]) if i < 2 else c.rjust(widths[i])  # noqa: E731
    return "\n".join("  ".join(cell(i, c) for i, c in enumerate(cells)) for cells in [head, *body])


def _is_suite(folder: Path) -> bool:
    """``folder`` is a checkout's ``benchmarks/``: the suite, and the references beside it."""
    root = folder.parent
    return (folder / SUITE_FILE).is_file() and all((root / f).is_file() for f in REFERENCE_FILES)


def find_benchmarks(directory: str | Path | None = None) -> Path | None:
    """The ``benchmarks/`` folder of a source checkout, or None.

    Looked for in ``directory``, ``$NPMDM_BENCHMARKS_DIR``, next to the package (an
    editable install) and in the current directory. A folder counts when it holds
    :data:`SUITE_FILE` and its parent the :data:`REFERENCE_FILES`. A ``directory`` that
    does not is a user's error (:class:`FileNotFoundError`).
    """
    here = Path(__file__).resolve().parent.parent / "benchmarks"
    found = (os.environ.get("NPMDM_BENCHMARKS_DIR"), here, Path.cwd() / "benchmarks")
    for c in [directory] if directory is not None else found:
        if c and _is_suite(Path(c)):
            return Path(c).resolve()
    if directory is not None:
        need = ", ".join([f"benchmarks/{SUITE_FILE}", *REFERENCE_FILES])
        raise FileNotFoundError(f"{directory}: not a checkout's benchmarks/ folder (needs {need})")
    return None


def load_module(path: Path, name: str) -> ModuleType:
    """Import ``path`` as module ``name`` (once; registered for dataclasses and pickling)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def load_suite(directory: Path) -> ModuleType:
    """``benchmarks/speed.py`` of a checkout (kernel vs plant alone vs the baselines)."""
    return load_module(directory / "speed.py", "npmdm_benchmarks_speed")
