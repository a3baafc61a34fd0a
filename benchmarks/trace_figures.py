"""CPU time of the trace figures, drawn one after another in one process.

Usage: ``python benchmarks/trace_figures.py RESULTS_ROOT`` on the results of a
``npmdm reproduce`` (or any folder of experiments run with ``--save-traces``). Prints the
CPU seconds per figure type (``report.traces.TRACE_FIGURES``) summed over every scenario,
and the total. The figures are written to their usual place (``plots/traces/``).
"""

from __future__ import annotations

import sys
import time
from collections import defaultdict
from pathlib import Path

import matplotlib.pyplot as plt  # noqa: F401  (import cost outside the measurement)

import npmdm_cli.report.traces as T


def main(root: Path) -> None:
    total: dict[str, float] = defaultdict(float)
    count = 0
    for d in sorted(p for p in root.iterdir() if (p / "traces").is_dir()):
        scenarios = T.trace_scenarios(d)
        if not scenarios:
            continue
        ctx = T._context(d)
        for sc in scenarios:
            for name in T.TRACE_FIGURES:
                c = time.process_time()
                T.render_figure(d, sc, ctx, name)
                total[name] += time.process_time() - c
                count += 1
            T._LOADED.clear()  # each scenario's traces loaded afresh, as in a report job
    for name, cpu in sorted(total.items(), key=lambda kv: -kv[1]):
        print(f"{name:16s} {cpu:6.2f} CPU-s")
    print(f"{'all':16s} {sum(total.values()):6.2f} CPU-s over {count} figures")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
