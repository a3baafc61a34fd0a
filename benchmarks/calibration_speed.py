"""Calibration speed: one fold's fit with the Jacobian's points batched and one at a time.

``python benchmarks/calibration_speed.py [CONFIG] [--fold NAME] [--budget N] [--jobs J]``
fits one fold of a cross-validation config twice in this process, first with
:func:`npmdm_cli.calibration.optimise.batch_map` (every finite-difference point of a
Jacobian in one :func:`~npmdm_cli.study.runner.run_matrix` call) and then with scipy's own
loop (one point per call), each in a fresh results folder so that no run is reused.
It prints the wall time per evaluation of both, their ratio and the load, and writes them
to ``benchmarks/calibration_speed.json``. The same budget runs the same points (the fit's
path does not depend on the batching), so the two walls compare like with like.

Defaults: ``configs/calibration/machine_cv.yaml``, fold ``t1617``, 12 evaluations, 2 jobs.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from npmdm_cli.calibration import optimise, session

ROOT = Path(__file__).resolve().parents[1]


def fit(config: Path, fold: str, budget: int, jobs: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        doc = session.calibrate(
            config, results_root=Path(tmp), jobs=jobs, max_evaluations=budget,
            folds=[fold], echo=lambda s: None,
        )  # fmt: skip
        wall = time.perf_counter() - t0
    entry = doc["folds"][fold]
    n = entry["n_evaluations"]
    return {"wall_s": wall, "evaluations": n, "s_per_evaluation": wall / max(1, n)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config", nargs="?", default=str(ROOT / "configs/calibration/machine_cv.yaml"))
    ap.add_argument("--fold", default="t1617")
    ap.add_argument("--budget", type=int, default=12)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    config = Path(a.config)
    load0 = os.getloadavg()[0]
    batched = fit(config, a.fold, a.budget, a.jobs)
    real = optimise.batch_map
    optimise.batch_map = lambda ev, count=True: None  # scipy's loop: one point per call
    try:
        sequential = fit(config, a.fold, a.budget, a.jobs)
    finally:
        optimise.batch_map = real
    out = {
        "config": str(config.relative_to(ROOT) if config.is_relative_to(ROOT) else config),
        "fold": a.fold,
        "budget": a.budget,
        "jobs": a.jobs,
        "cpus": os.cpu_count(),
        "load_1min": [round(load0, 2), round(os.getloadavg()[0], 2)],
        "batched": batched,
        "sequential": sequential,
        "sequential_over_batched": sequential["s_per_evaluation"] / batched["s_per_evaluation"],
    }
    (Path(__file__).with_name("calibration_speed.json")).write_text(json.dumps(out, indent=2))
    print(
        f"{a.fold}: batched {batched['s_per_evaluation']:.2f} s/evaluation "
        f"({batched['evaluations']} in {batched['wall_s']:.0f} s), one at a time "
        f"{sequential['s_per_evaluation']:.2f} s/evaluation: x{out['sequential_over_batched']:.2f} "
        f"(load {out['load_1min'][0]:.1f} -> {out['load_1min'][1]:.1f} on {out['cpus']} CPUs)"
    )


if __name__ == "__main__":
    main()
