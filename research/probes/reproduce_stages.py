"""Wall and CPU time of a cold ``npmdm reproduce --jobs 2`` per stage, in one process.

Usage: ``python research/probes/reproduce_stages.py RESULTS_DIR [-v]`` (an empty folder: every
run is computed; the numba cache should be warm). Wraps the stage functions (the runs of
each experiment, its report, the claims and the catalogue page) and prints, per stage, the
number of calls, the wall time, the CPU of this process and the CPU of its children (the
figure workers). What is not in a stage (imports, config selection, the reproduction
table) is the total minus their sum. The reports are drawn in this process, one
experiment after its runs (``reproduce`` itself overlaps them with the next experiment's
runs in a child process, :mod:`npmdm_cli.report.background`, which this probe replaces by
the serial order so that each stage can be timed).
"""

from __future__ import annotations

import resource
import sys
import time
from pathlib import Path

t0 = time.perf_counter()
c0 = time.process_time()

import npmdm_cli.report.pages as pages  # noqa: E402
import npmdm_cli.thesis.reproduce as reproduce  # noqa: E402
import npmdm_cli.thesis.runs as runs  # noqa: E402

LOG: list[tuple[str, float, float, float, str]] = []


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _wrap(module, name: str, tag: str) -> None:
    inner = getattr(module, name)

    def timed(*args, **kwargs):
        w, c, k = time.perf_counter(), time.process_time(), _children_cpu()
        out = inner(*args, **kwargs)
        what = Path(str(args[0])).stem if args else ""
        LOG.append(
            (tag, time.perf_counter() - w, time.process_time() - c, _children_cpu() - k, what)
        )
        return out

    setattr(module, name, timed)


class _Serial:
    """Stand-in for :class:`~npmdm_cli.report.background.BackgroundReports`: report inline."""

    def __init__(self, jobs: int, warm: bool = True) -> None:
        self.jobs = jobs

    def submit(self, results_dir: Path) -> None:
        pages.report_experiment(results_dir, jobs=self.jobs)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        return None


def main(results: Path) -> None:
    runs.BackgroundReports = _Serial
    _wrap(runs, "run_experiment", "runs")
    _wrap(pages, "report_experiment", "report")
    _wrap(reproduce, "write_claims", "claims")
    _wrap(reproduce, "report_catalogue", "catalogue")
    reproduce.reproduce(None, results, jobs=2, echo=lambda line: None)
    total_wall, total_cpu = time.perf_counter() - t0, time.process_time() - c0
    staged = 0.0
    for tag in ("runs", "report", "claims", "catalogue"):
        rows = [r for r in LOG if r[0] == tag]
        wall = sum(r[1] for r in rows)
        staged += wall
        print(
            f"{tag:9s} n={len(rows):2d}  wall {wall:6.2f} s  CPU {sum(r[2] for r in rows):6.2f} s"
            f"  children {sum(r[3] for r in rows):6.2f} s"
        )
    if "-v" in sys.argv:
        for tag, wall, cpu, kids, what in LOG:
            print(f"  {tag:9s} {what:34s} wall {wall:6.2f} s  CPU {cpu:6.2f} + {kids:6.2f} s")
    print(
        f"total     wall {total_wall:6.2f} s  CPU {total_cpu + _children_cpu():6.2f} s  "
        f"outside the stages {total_wall - staged:5.2f} s wall"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]))  # -v after it: one line per stage call
