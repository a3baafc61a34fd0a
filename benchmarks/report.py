"""The whole benchmark report: per-preset speed, compile time, memory, parallel runs, targets.

:func:`full_report` gathers the sections (``speed``, ``costs``, ``parallel``);
:func:`report_markdown` renders them for ``results.md`` (``run_all.py``).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from costs import compile_times, peak_memory, prepare_cost
from parallel import batch_when_free
from speed import LARGEST_PRESET, bench, notes, short_report, table_lines

TARGETS = {
    "ratio_vs_python": 10.0,  # kernel >= 10x the Python loop, every preset
    "ratio_vs_solve_ivp": 300.0,  # kernel >= 300x solve_ivp, every preset
    "controller_ns_largest": 100.0,  # controller <= 100 ns/sample for dfmrac_un
    "batch_speedup": 1.7,  # 8 runs on 2 cores
}


def full_report(
    duration_s: float = 2.0,
    repeat: int = 9,
    python_duration_s: float = 0.2,
    ivp_duration_s: float = 0.05,
    baseline_repeat: int = 3,
    baselines: bool = True,
    presets: Sequence[str] | None = None,
    batch_repeat: int = 7,
) -> dict[str, Any]:
    """Everything: per-preset rows, compile times, peak memory, batch speed-up."""
    rows = bench(
        duration_s, repeat, python_duration_s, ivp_duration_s, baseline_repeat, baselines, presets
    )
    rep = short_report(rows, duration_s, repeat, python_duration_s, ivp_duration_s,
                       baseline_repeat)  # fmt: skip
    methods = ("kernel", "python", "solve_ivp") if baselines else ("kernel",)
    memory = [peak_memory(m, LARGEST_PRESET, 0.2) for m in methods]
    memory.append(peak_memory("kernel", LARGEST_PRESET, 20.0))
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


def report_markdown(report: dict[str, Any]) -> str:
    lines = ["# npmdm kernel benchmark", "", "## Per preset", ""]
    lines += table_lines(report["rows"], markdown=True) + [""]
    lines += ["- " + n for n in notes(report)]
    if any(k in report for k in ("compile", "memory", "batch")):
        lines += ["", "## Compile time, memory, parallel runs"]
        lines += _extra_lines(report, md=True)
    lines += ["", "## Targets", ""] + ["- " + t for t in target_lines(report)]
    return "\n".join(lines) + "\n"
