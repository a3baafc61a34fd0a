"""Speed of the compiled kernel against two baselines, per controller preset (cf. Figure 58).

Workload: :func:`npmdm_cli.bench.bench_config` (a noisy 100 nm, 0.5 Hz sine, the Table-10
plant with the atan sign, the classical DOB, PI-SFC with feed-forward, Ts = 0.1 ms), one
controller preset at a time. For each preset :func:`bench` measures

* the kernel (``simulation.prepare`` once, then ``simulation.run``), best of ``repeat``;
* the plant alone (``plant.simulate_open_loop``: the same RK4 substeps driven by the
  kernel's own input sequence ``u[k]``, so that the friction sees the same velocities). The
  controller's own cost per sample is ``kernel - plant-only``: sensor, differentiator,
  PI-SFC + feed-forward, DOB, adaptive law, reference model, error output and the
  per-sample divergence checks. ``adaptive`` is ``kernel(preset) - kernel(pi_sfc)``, a
  difference of two noisy timings: below :func:`adaptive_resolution` it is shown as
  ``<N`` (N ns the resolution), never as a negative cost;
* the pure-Python twin of the kernel (``tests/reference/python_loop.py``, same arithmetic);
* ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, max_step Ts) on the continuous-time
  closed loop (``tests/reference/solve_ivp_loop.py``); its speed is counted in controller-sample
  equivalents of simulated time. The loop models the integral law and its robust variants
  as ODEs; a derivative-free law (a delay equation) it runs as the PI-SFC alone, so those
  rows leave ``x solve_ivp`` empty (``ivp_compares: False``) rather than compare unlike
  loops, and a preset the loop refuses leaves every solve_ivp column empty.

The baselines are slow, so they run on shorter simulated times and are scaled per sample.
``npmdm bench --full`` loads this file from a checkout; ``run_all.py`` imports it.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from npmdm_cli.bench import WORKLOAD, bench_config, best_of, load_module, truncate
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study.simulation import KernelInputs, prepare, run

HERE = Path(__file__).resolve().parent
REFERENCE = HERE.parent / "tests" / "reference"  # the tests' twin and solve_ivp loop
LARGEST_PRESET = "dfmrac_un"


def load_baselines() -> tuple[ModuleType, ModuleType]:
    """``(python_loop, solve_ivp_loop)`` of the checkout's ``tests/reference/``."""
    return (
        load_module(REFERENCE / "python_loop.py", "npmdm_reference_python_loop"),
        load_module(REFERENCE / "solve_ivp_loop.py", "npmdm_reference_solve_ivp_loop"),
    )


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
        best_k = min(best_k, best_of(lambda: run(inputs), 1))
        best_p = min(best_p, best_of(lambda: simulate_open_loop(x0, u, pp, ts, sub), 1))
    return float(best_k), float(best_p)


#: The smallest ``adaptive`` cost told apart from timing noise, relative to the PI-SFC's
#: ns per sample (best-of timings of one machine vary by a few per cent).
ADAPTIVE_RESOLUTION = 0.05


def adaptive_resolution(pi_ns: float) -> float:
    """ns per sample below which ``kernel(preset) - kernel(pi_sfc)`` is noise."""
    return ADAPTIVE_RESOLUTION * pi_ns


def set_adaptive(rows: list[dict[str, Any]]) -> None:
    """Each row's ``adaptive_ns_per_step`` against the ``pi_sfc`` row, in place: never
    negative, and ``adaptive_resolution_ns`` set where the difference is below it."""
    pi_ns = rows[[r["controller"] for r in rows].index("pi_sfc")]["ns_per_step"]
    for r in rows:
        cost = r["ns_per_step"] - pi_ns
        below = r["controller"] != "pi_sfc" and cost < adaptive_resolution(pi_ns)
        r["adaptive_ns_per_step"] = max(cost, 0.0)
        r["adaptive_resolution_ns"] = adaptive_resolution(pi_ns) if below else None


def ivp_compares(ivp: ModuleType, law: str) -> bool:
    """Whether the solve_ivp loop integrates ``law`` itself (not the PI-SFC in its place)."""
    from npmdm_cli.control.laws import LAWS

    return law == "none" or LAWS[law] in ivp.ODE_LAWS


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


def bench(
    duration_s: float = 0.5,
    repeat: int = 15,
    python_duration_s: float = 0.02,
    ivp_duration_s: float = 0.01,
    baseline_repeat: int = 2,
    baselines: bool = True,
    presets: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """One row per preset (see the module doc); ``baselines=False`` skips the baselines.

    Speeds are controller samples per second (``steps_per_s``) and ns per sample
    (``ns_per_step``); ``substeps_per_s`` counts the plant's RK4 substeps.
    """
    cfg = bench_config(max(duration_s, python_duration_s, ivp_duration_s))
    mods = load_baselines() if baselines else None
    n_kernel = int(round(duration_s / cfg.sample_time_s))
    names = list(presets) if presets is not None else [c.label for c in cfg.controllers]
    if "pi_sfc" not in names:
        names = ["pi_sfc", *names]  # the reference of the adaptive share
    rows: list[dict[str, Any]] = []
    for name in names:
        ctrl = next(c for c in cfg.controllers if c.label == name)
        full = prepare(cfg, ctrl, 1)
        inputs = truncate(full, n_kernel)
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
            "ivp_compares": None,
            "ratio_vs_solve_ivp": None,
        }
        if mods is not None and (presets is None or name in presets):
            row.update(
                _baselines(mods, cfg, full, python_duration_s, ivp_duration_s, baseline_repeat)
            )
            row["ratio_vs_python"] = _ratio(row["steps_per_s"], row["python_steps_per_s"])
            row["ivp_compares"] = row["ivp_steps_per_s"] is not None and ivp_compares(
                mods[1], row["law"]
            )
            if row["ivp_compares"]:
                row["ratio_vs_solve_ivp"] = _ratio(row["steps_per_s"], row["ivp_steps_per_s"])
        rows.append(row)
    set_adaptive(rows)
    if presets is not None and "pi_sfc" not in presets:
        rows = rows[1:]
    return rows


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
    py_in = truncate(inputs, n_py)
    t_py = best_of(lambda: pl.run(py_in), repeat)
    n_iv = int(round(ivp_duration_s / cfg.sample_time_s))
    iv_in = truncate(inputs, n_iv)
    python = {"python_samples": n_py, "python_steps_per_s": n_py / t_py}
    try:
        atol = iv.pilot_atol(cfg, iv_in, ivp_duration_s)
        best = None
        for _ in range(repeat):
            res = iv.simulate(cfg, iv_in, ivp_duration_s, atol=atol)
            if best is None or res.wall_s < best.wall_s:
                best = res
    except ValueError as exc:  # a preset the loop does not model: say so, time nothing
        return {**python, "ivp_model": f"not modelled: {exc}"}
    assert best is not None
    return {
        **python,
        "ivp_samples": best.samples,
        "ivp_steps_per_s": best.samples / best.wall_s,
        "ivp_solver_steps_per_sample": best.n_steps / best.samples,
        "ivp_nfev_per_sample": best.nfev / best.samples,
        "ivp_model": best.model,
        "ivp_success": best.success,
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


def notes(report: dict[str, Any]) -> list[str]:
    s = report["settings"]
    return [
        f"Workload: {report['workload']}.",
        f"Kernel: {s['kernel_duration_s']:g} s of simulated time per run, best of {s['repeat']}. "
        f"Python loop on {s['python_duration_s']:g} s and solve_ivp on {s['ivp_duration_s']:g} s "
        f"of simulated time (best of {s['baseline_repeat']}), scaled per controller sample.",
        "plant ns: plant.simulate_open_loop (same RK4 substeps, driven by the kernel's u[k]); "
        "controller ns = kernel - plant ns (sensor, differentiator, PI-SFC+FF, DOB, adaptive "
        "law, reference model, outputs, checks); adaptive ns = kernel - kernel(pi_sfc), "
        f"'<N' where it is below the resolution N ({ADAPTIVE_RESOLUTION:.0%} of the PI-SFC's).",
        "solve_ivp: RK45, rtol 1e-8, atol 1e-8 x each state's peak, max_step Ts, on the "
        "continuous-time loop; samples/s = simulated time / Ts per wall second. Derivative-free "
        "laws are delay equations, not ODEs: the loop integrates PI-SFC+FF+DOB in their place, "
        "so their 'x solve_ivp' is left empty ('-').",
        f"Machine: {report['cpu_count']} CPUs, load average "
        f"{', '.join(f'{x:.2f}' for x in report['load_average'])} (shared; timings are best-of).",
    ]


def report_text(report: dict[str, Any]) -> str:
    lines = table_lines(report["rows"]) + [""] + notes(report)
    return "\n".join(lines)


def _f(x: Any, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def _adaptive(row: dict[str, Any]) -> str:
    """The adaptive ns cell: the cost, or ``<N`` below the resolution N."""
    if row.get("adaptive_resolution_ns") is not None:
        return f"<{row['adaptive_resolution_ns']:.0f}"
    return _f(row["adaptive_ns_per_step"], ".0f")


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
            _adaptive(r),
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
