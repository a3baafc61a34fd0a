"""Run the whole benchmark and write ``benchmarks/results.md`` (and ``results.json``).

    python benchmarks/run_all.py              # 5-8 minutes on the 2-core machine
    python benchmarks/run_all.py --quick      # short runs, no kernel variants (~2 minutes)
    python benchmarks/run_all.py --redo batch # re-measure one section of results.json
    python benchmarks/run_all.py --redo overhead  # per-run work outside the kernel

Sections: per-preset speed (kernel, Python loop, solve_ivp; controller cost), JIT compile
time cold and warm, peak memory, 8 runs on 2 workers (numba threads vs processes vs
serial), the friction's cost per call, and candidate kernel speed-ups (patched copies of
the package, see ``kernel_variants.py``). The sections live in ``speed.py`` (per preset),
``costs.py`` (compile time, memory, prepare), ``parallel.py`` (batch speed-up) and
``report.py`` (targets, Markdown); ``fresh/`` holds the scripts run in fresh processes. The machine is shared: every number is a best of
several repetitions, and the load average is printed with it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import report as R  # noqa: E402
from costs import prepare_cost, run_overhead  # noqa: E402
from kernel_variants import PRESETS as VARIANT_PRESETS  # noqa: E402
from kernel_variants import function_latency, measure  # noqa: E402
from kernel_variants import markdown as variants_markdown  # noqa: E402
from parallel import batch_when_free  # noqa: E402
from speed import LARGEST_PRESET  # noqa: E402

from npmdm_cli.bench import bench_config  # noqa: E402


def analysis(report: dict) -> list[str]:
    """Conclusions computed from the numbers in ``report``."""
    rows = {r["controller"]: r for r in report["rows"]}
    out = []
    share = [r["plant_ns_per_step"] / r["ns_per_step"] for r in rows.values()]
    out.append(
        f"The plant dominates the kernel: the RK4 plant alone is {min(share):.0%}-{max(share):.0%} "
        f"of the time per sample ({rows['pi_sfc']['substeps']} RK4 substep(s) per sample at "
        f"k_atg = {bench_config().plant.k_atg:g}: 4 friction evaluations per substep, each a "
        "dependent pow -> exp chain with an atan beside it)."
    )
    if "friction_latency" in report:
        lat = report["friction_latency"]
        pi = rows.get("pi_sfc")
        per = pi["plant_ns_per_step"] / (4 * pi["substeps"]) if pi else float("nan")
        out.append(
            f"Friction latency per call: pow {lat['pow']:.0f} ns, exp {lat['exp']:.0f} ns, atan "
            f"{lat['atan']:.0f} ns, the whole stribeck_force {lat['stribeck_force']:.0f} ns; the "
            f"plant-only run spends {per:.0f} ns per friction evaluation, so the plant is "
            "latency-bound by it."
        )
    big = rows.get(LARGEST_PRESET)
    if big:
        out.append(
            f"Controller cost of {LARGEST_PRESET} ({big['n_features']} regressors): "
            f"{big['controller_ns_per_step']:.0f} ns per sample (kernel - plant alone); "
            f"{big['adaptive_ns_per_step']:.0f} ns of it on top of the PI-SFC."
        )
    b = report.get("batch")
    if b:
        best = max(
            ("simulate_batch threads", b["speedup_threads"]),
            ("process pool (warm)", b["speedup_processes_warm"]),
            ("process pool (started per batch)", b["speedup_processes_cold"]),
            key=lambda kv: kv[1],
        )
        out.append(
            f"Parallel runs: best is {best[0]} at {best[1]:.2f}x (the machine offered "
            f"{b['ideal_speedup']:.2f}x to a trivially parallel loop at the time). A "
            f"{b['duration_s']:g} s run costs only {b['serial_s'] / b['n_runs'] * 1e3:.1f} ms of "
            "kernel, so a process pool's pickling (about 1.3 ms for a 2 s run's 0.6 MB of "
            "prepared arrays), IPC and fork weigh against the work; prepare() costs "
            f"{b['prepare_s'] / b['n_runs'] * 1e3:.1f} ms per run and only processes run it in "
            "parallel."
        )
    pc = report.get("prepare")
    if pc:
        d, o = pc["default"]["mean_s"] * 1e3, pc["openblas_1"]["mean_s"] * 1e3
        out.append(
            f"prepare() costs {d:.1f} ms per run with OpenBLAS's default thread pool and "
            f"{o:.1f} ms with OPENBLAS_NUM_THREADS=1 (mean of {pc['n']}): its LAPACK calls are "
            "on 2x2 to 10x10 matrices, where the BLAS threads only add wake-up and, on a busy "
            "machine, waiting. The package should pin BLAS to one thread."
        )
    return out


def sweep_times(config: Path, repeat: int = 2) -> list[dict]:
    """Wall time of ``npmdm run CONFIG --jobs J`` (fresh output folder) for J = 1, 2, with the
    BLAS threads as found and with ``OPENBLAS_NUM_THREADS=1``; the four settings are run in
    turn, ``repeat`` rounds, best of each."""
    import os
    import subprocess
    import tempfile
    import time

    best: dict[tuple[str, int], float] = {}
    for _ in range(repeat):
        for blas in ("default", "1"):
            env = dict(os.environ)
            env.pop("OPENBLAS_NUM_THREADS", None)
            if blas == "1":
                env["OPENBLAS_NUM_THREADS"] = "1"
            for jobs in (1, 2):
                with tempfile.TemporaryDirectory() as tmp:
                    cmd = [sys.executable, "-c", "from npmdm_cli.cli import main; main()", "run",
                           str(config), "--out", tmp, "--jobs", str(jobs)]  # fmt: skip
                    t0 = time.perf_counter()
                    subprocess.run(cmd, env=env, check=True, capture_output=True)
                    t = time.perf_counter() - t0
                best[blas, jobs] = min(t, best.get((blas, jobs), float("inf")))
    return [{"openblas_num_threads": b, "jobs": j, "wall_s": t} for (b, j), t in best.items()]


def render(report: dict) -> str:
    md = R.report_markdown(report)
    lat = report["friction_latency"]
    md += "\n## Where the time goes\n\n"
    md += "Latency per call in a dependent chain (ns): "
    md += ", ".join(f"{k} {v:.1f}" for k, v in lat.items()) + "\n\n"
    if "variants" in report:
        md += (
            "Candidate kernel changes, measured on patched copies of the package "
            "(`benchmarks/kernel_variants.py`), ns per sample (difference to the unpatched "
            "copy); 'identical' compares the error signals bit for bit:\n\n"
        )
        md += variants_markdown(report["variants"]) + "\n"
    if report.get("overhead"):
        o = report["overhead"]
        md += (
            f"Per-run work outside the kernel, `python benchmarks/costs.py` ({o['n_runs']} runs "
            f"of {o['config']}, serial, best of the sweeps; load {o['load_before'][0]:.1f}): "
            f"prepare {o['prepare']:.2f} s + metrics {o['metrics']:.2f} s + records "
            f"{o['record']:.2f} s = {o['outside']:.2f} s against {o['kernel']:.2f} s of kernel, "
            f"ratio {o['ratio']:.3f} (target <= 0.10).\n\n"
        )
    if "sweep" in report:
        md += (
            f"A whole sweep from scratch, `npmdm run {report['sweep']['config']}`, best of 2 "
            "rounds:\n\n| OPENBLAS_NUM_THREADS | --jobs | wall (s) |\n|---|---:|---:|\n"
        )
        for t in report["sweep"]["times"]:
            md += f"| {t['openblas_num_threads']} | {t['jobs']} | {t['wall_s']:.1f} |\n"
        md += "\n"
    md += "## Conclusions\n\n"
    md += "\n".join("- " + line for line in analysis(report)) + "\n"
    return md


SWEEP = HERE.parent / "configs" / "sine_sweep.yaml"


def main() -> None:
    ap = argparse.ArgumentParser(description="run all benchmarks, write results.md")
    ap.add_argument("--quick", action="store_true", help="short runs, no kernel variants")
    ap.add_argument("--out", type=Path, default=HERE / "results.md")
    ap.add_argument(
        "--redo",
        choices=["batch", "prepare", "sweep", "overhead", "variants"],
        action="append",
        help="re-measure only this section of the existing results.json (the machine is "
        "shared: the batch speed-up needs a moment with both cores free)",
    )
    a = ap.parse_args()
    json_path = a.out.with_suffix(".json")
    if a.redo:
        report = json.loads(json_path.read_text())
        for sec in a.redo:
            if sec == "batch":
                report["batch"] = batch_when_free(9, attempts=20, wait_s=15.0)
            elif sec == "prepare":
                report["prepare"] = prepare_cost()
            elif sec == "overhead":
                report["overhead"] = run_overhead(SWEEP, repeat=2) if SWEEP.is_file() else {}
            elif sec == "variants":
                report["variants"] = measure(None, VARIANT_PRESETS, 1.0, 15, 2)
            elif SWEEP.is_file():
                report["sweep"] = {"config": "configs/sine_sweep.yaml", "times": sweep_times(SWEEP)}
    else:
        if a.quick:
            report = R.full_report(0.25, 9, 0.05, 0.01, 2, batch_repeat=3)
        else:
            report = R.full_report(0.5, 61, 0.2, 0.05, 3, batch_repeat=9)
        report["friction_latency"] = function_latency()
        if SWEEP.is_file():
            report["overhead"] = run_overhead(SWEEP, repeat=1 if a.quick else 2)
        if not a.quick:
            report["variants"] = measure(None, VARIANT_PRESETS, 1.0, 15, 2)
            if SWEEP.is_file():
                report["sweep"] = {"config": "configs/sine_sweep.yaml", "times": sweep_times(SWEEP)}
    md = render(report)
    a.out.write_text(md)
    json_path.write_text(json.dumps(report, indent=2, default=float) + "\n")
    print(md)


if __name__ == "__main__":
    main()
