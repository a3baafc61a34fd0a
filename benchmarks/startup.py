"""Stage costs of the CLI: start-up, and the work per run outside the kernel.

Run from the repository root::

    python benchmarks/startup.py [--repeat 5] [--out benchmarks/startup.json] [--startup-only]
                                 [--baseline OTHER_CHECKOUT]

Measures (wall and CPU seconds, best of ``--repeat``, in fresh interpreters for the start-up;
each child runs this checkout's code, ``PYTHONPATH`` set to it):

* ``python -c pass``, ``npmdm --help``, ``npmdm --version`` and
  ``npmdm validate configs/sine_sweep.yaml``, and their margin over ``python -c pass``.
  validate is measured twice: *warm*, the user cache folder (``XDG_CACHE_HOME``, a
  temporary one) left by an earlier validate, and *cold*, an empty cache folder for every
  repeat (a fresh clone). Since validate decides the design by numpy
  (:mod:`npmdm_cli.study.design_check`) and keeps nothing in that folder, the two should
  agree; before that, the warm one skipped a design recorded as succeeding;
* with ``--baseline``, the same commands for another checkout (``PYTHONPATH`` on it),
  alternating with this one command by command, and this checkout's margin over the
  baseline's;
* for every run of ``configs/sine_sweep.yaml`` (numba cache warm, one warm-up run first):
  design (Section 1.4.4), preparation of the kernel inputs (reference, noise, filters),
  the kernel, the metrics (Eq. 35-36 and the spectrum), and writing the run's record;
  summed over the sweep, with the share of the non-kernel stages in the kernel time.

The machine's load average is written beside the figures: on a shared machine the
absolute times vary, the ratios less so.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "sine_sweep.yaml"


def _run_cpu(cmd: list[str], tree: Path, env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU (user + system, from ``getrusage`` of the child) seconds of ``cmd``.

    Run in ``tree``: ``python -m`` puts the working directory before ``PYTHONPATH``.
    """
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, cwd=tree, env=env)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def _env(checkout: Path, cache: Path | None) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    if cache is not None:
        env["XDG_CACHE_HOME"] = str(cache)
    return env


def startup(repeat: int, baseline: Path | None = None) -> dict[str, float]:
    """Wall and CPU time of each command in a fresh interpreter (best of ``repeat``).

    On a loaded machine the CPU time (user + system) is the steadier figure. With
    ``baseline``, each command also runs for that checkout, alternating with this one.
    """
    npmdm = [sys.executable, "-m", "npmdm_cli.cli"]
    validate = [*npmdm, "validate", str(CONFIG)]
    cmds = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "npmdm --help": [*npmdm, "--help"],
        "npmdm --version": [*npmdm, "--version"],
        "npmdm validate configs/sine_sweep.yaml": validate,  # warm: the cache of a validate
        "npmdm validate configs/sine_sweep.yaml (cold: design solved)": validate,  # empty cache
    }
    trees = {"": ROOT} if baseline is None else {"": ROOT, "baseline ": baseline.resolve()}
    tmp = Path(tempfile.mkdtemp(prefix="npmdm-startup-"))
    out: dict[str, float] = {}
    try:
        for label, tree in trees.items():  # the warm cache: one validate records the design
            where = subprocess.run(
                [sys.executable, "-c", "import npmdm_cli; print(npmdm_cli.__file__)"],
                check=True,
                capture_output=True,
                text=True,
                cwd=tree,
                env=_env(tree, None),
            ).stdout.strip()
            if not Path(where).is_relative_to(tree):  # e.g. an editable install elsewhere
                raise SystemExit(f"{label or 'this '}checkout {tree} runs {where}")
            subprocess.run(
                validate,
                check=True,
                capture_output=True,
                cwd=tree,
                env=_env(tree, tmp / f"warm{len(label)}"),
            )
        best: dict[str, list[float]] = {}
        for i in range(repeat):
            for name, cmd in cmds.items():
                for label, tree in trees.items():  # alternating: the same load for both
                    if name.startswith("python"):
                        cache = None
                    elif "cold" in name:
                        cache = tmp / f"cold{len(label)}-{i}"  # empty, as in a fresh clone
                    else:
                        cache = tmp / f"warm{len(label)}"
                    wall, cpu = _run_cpu(cmd, tree, _env(tree, cache))
                    b = best.setdefault(label + name, [float("inf"), float("inf")])
                    b[0], b[1] = min(b[0], wall), min(b[1], cpu)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for key, (wall, cpu) in best.items():
        out[f"{key} wall"], out[f"{key} cpu"] = wall, cpu
    for kind in ("wall", "cpu"):
        for label in trees:
            base = out[f"{label}python -c pass {kind}"]
            for name in list(cmds)[1:]:
                out[f"{label}{name} {kind} over python -c pass"] = (
                    out[f"{label}{name} {kind}"] - base
                )
        if baseline is not None:
            for name in list(cmds)[1:]:
                out[f"{name} {kind} over python -c pass, this / baseline"] = (
                    out[f"{name} {kind} over python -c pass"]
                    / out[f"baseline {name} {kind} over python -c pass"]
                )
    return out


def stages(repeat: int) -> dict[str, float]:
    """Seconds per stage summed over the runs of sine_sweep (best of ``repeat`` sweeps)."""
    from npmdm_cli.study import records, rows
    from npmdm_cli.study.designs import make_design
    from npmdm_cli.study.experiment import build_runs
    from npmdm_cli.study.simulation import prepare, run

    _, _, runs, _ = build_runs(CONFIG, None)
    run(prepare(runs[0].scenario, runs[0].ctrl, runs[0].noise_seed))  # compile / load cache
    tmp = Path(tempfile.mkdtemp(prefix="npmdm-stages-"))
    best: dict[str, float] = {}
    try:
        for _ in range(repeat):
            tot = dict.fromkeys(("design", "prepare", "kernel", "metrics", "record"), 0.0)
            for r in runs:
                cfg = r.scenario
                t0 = time.perf_counter()
                make_design(cfg)
                t1 = time.perf_counter()
                inputs = prepare(cfg, r.ctrl, r.noise_seed)
                t2 = time.perf_counter()
                out = run(inputs)
                t3 = time.perf_counter()
                row = rows.finish_row(r, rows.base_row(r), inputs, out)  # the metrics
                t4 = time.perf_counter()
                records.atomic_write_text(tmp / f"{r.key}.json", json.dumps(row, default=str))
                t5 = time.perf_counter()
                tot["design"] += t1 - t0
                tot["prepare"] += t2 - t1  # includes the design prepare() makes itself
                tot["kernel"] += t3 - t2
                tot["metrics"] += t4 - t3
                tot["record"] += t5 - t4  # the JSON record, written atomically
            for k, v in tot.items():
                best[k] = min(best.get(k, float("inf")), v)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    outside = best["prepare"] + best["metrics"] + best["record"]
    best["n_runs"] = len(runs)
    best["outside_kernel"] = outside
    best["outside_over_kernel"] = outside / best["kernel"]
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "startup.json")
    ap.add_argument("--startup-only", action="store_true", help="skip the per-run stages")
    ap.add_argument(
        "--baseline", type=Path, help="another checkout to time alternately (start-up only)"
    )
    args = ap.parse_args()
    load = os.getloadavg()
    report = {
        "load_average_before": [round(x, 2) for x in load],
        "cpus": os.cpu_count(),
        "baseline": None if args.baseline is None else str(args.baseline),
        "startup_s": startup(args.repeat, args.baseline),
        "sine_sweep_stages_s": None if args.startup_only else stages(max(1, args.repeat // 2)),
        "load_average_after": [round(x, 2) for x in os.getloadavg()],
    }
    args.out.write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
