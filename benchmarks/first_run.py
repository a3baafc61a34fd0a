"""The first run on an empty numba cache against the same run warm, side by side.

Run from the repository root::

    python benchmarks/first_run.py [--config configs/sine_sweep.yaml] [--jobs 1 2]
                                   [--rounds 1] [--baseline OTHER_CHECKOUT]

For each ``--jobs`` value and round, ``npmdm run CONFIG --jobs N`` runs twice in fresh
interpreters, each into a fresh results folder: *cold*, with ``NUMBA_CACHE_DIR`` an empty
temporary folder (a fresh clone: the kernel is compiled), then *warm*, on the cache the cold
run left. It prints the wall and CPU seconds (``getrusage`` of the child) of both and the
ratios cold / warm of both (the target is at most 2; on a shared machine the CPU ratio is
the one to compare), and whether the cold run announced the compile
on stderr. With ``--baseline`` the same commands run for another checkout, alternating with
this one, so both see the same load. The load average is printed beside each row.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MESSAGE = "compiling the simulation kernel"


def timed(cmd: list[str], tree: Path, env: dict[str, str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``cmd`` run in ``tree``, and its stderr."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), proc.stderr


def cold_and_warm(tree: Path, config: Path, jobs: int, tmp: Path) -> dict[str, float | bool]:
    """One cold and one warm ``npmdm run`` of ``config`` with ``--jobs jobs`` for ``tree``."""
    cache = Path(tempfile.mkdtemp(prefix="numba-", dir=tmp))
    env = {
        **os.environ,
        "PYTHONPATH": str(tree),
        "NUMBA_CACHE_DIR": str(cache),
        "XDG_CACHE_HOME": str(cache / "xdg"),
    }
    env.pop("CI", None)
    out: dict[str, float | bool] = {}
    for phase in ("cold", "warm"):
        results = Path(tempfile.mkdtemp(prefix=f"{phase}-", dir=tmp))
        cmd = [sys.executable, "-m", "npmdm_cli.cli", "run", str(config), "--jobs", str(jobs)]
        wall, cpu, err = timed([*cmd, "--out", str(results)], tree, env)
        out[f"{phase} wall"], out[f"{phase} cpu"] = wall, cpu
        out[f"{phase} says compiling"] = MESSAGE in err
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=ROOT / "configs" / "sine_sweep.yaml")
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--baseline", type=Path, help="another checkout, run alternately")
    args = ap.parse_args()
    trees = {"this": ROOT}
    if args.baseline is not None:
        trees["baseline"] = args.baseline.resolve()
    tmp = Path(tempfile.mkdtemp(prefix="npmdm-first-run-"))
    print(
        "tree      jobs  cold wall / CPU   warm wall / CPU   cold/warm wall / CPU  says    load",
        flush=True,
    )
    try:
        for _ in range(args.rounds):
            for jobs in args.jobs:
                for name, tree in trees.items():
                    r = cold_and_warm(tree, args.config.resolve(), jobs, tmp)
                    says = ("yes" if r["cold says compiling"] else "no") + (
                        "/yes" if r["warm says compiling"] else "/no"
                    )
                    print(
                        f"{name:9} {jobs:4}  {r['cold wall']:6.1f} / {r['cold cpu']:5.1f} s"
                        f"   {r['warm wall']:6.1f} / {r['warm cpu']:5.1f} s"
                        f"   {r['cold wall'] / r['warm wall']:8.2f}x / "
                        f"{r['cold cpu'] / r['warm cpu']:5.2f}x   {says:8}"
                        f"{os.getloadavg()[0]:.1f}",
                        flush=True,
                    )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
