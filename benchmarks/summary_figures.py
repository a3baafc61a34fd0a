"""CPU time of each experiment's summary figures, ``errors.png`` and ``published.png``.

For every experiment directory of RESULTS_DIR (one holding ``manifest.json``), the report's
task list is prepared (:func:`npmdm_cli.report.pages._prepare`, with the figures' cache
sidecars and the report stamp removed first so every figure is stale) and each task without
``parts`` (those are :func:`npmdm_cli.report.plots.errors_plot` and
:func:`npmdm_cli.report.plots.comparison_plot`; the trace figures have parts) is run once,
timed with :func:`time.process_time` (CPU of this process: the machine is shared, wall time
is not comparable). Prints the CPU-s per figure function and of the preparation and
finishing steps. The figures are rewritten in place.

Usage: ``python benchmarks/summary_figures.py RESULTS_DIR`` (results of ``npmdm reproduce``),
with ``PYTHONPATH`` naming the tree to measure; alternate trees to compare them.
"""

import sys
import time
from collections import defaultdict
from pathlib import Path

import matplotlib.pyplot as plt  # noqa: F401  (imported before timing, as the report has it)

import npmdm_cli.report.pages as pages


def main(root: Path) -> None:
    tot: dict[str, float] = defaultdict(float)
    n: dict[str, int] = defaultdict(int)
    prep = fin = 0.0
    for d in sorted(p for p in root.iterdir() if (p / "manifest.json").is_file()):
        for f in (d / "plots").rglob("*.hash"):
            if f.is_file():
                f.unlink()
        (d / ".report-stamp.json").unlink(missing_ok=True)
        c = time.process_time()
        tasks, state = pages._prepare(d)
        prep += time.process_time() - c
        for t in tasks:
            if t.parts:
                continue
            c = time.process_time()
            t.fn(*t.args)
            tot[t.fn.__name__] += time.process_time() - c
            n[t.fn.__name__] += 1
        c = time.process_time()
        pages._finish(state)
        fin += time.process_time() - c
    for k in tot:
        print(f"{k:18s} n={n[k]:2d} {tot[k]:6.2f} CPU-s")
    print(
        f"prepare (tables, comparison, trace task setup) {prep:.2f}  finish (pages, stamp) {fin:.2f}"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]))
