"""Peak memory of one run of METHOD (kernel, python, solve_ivp), see costs.peak_memory.

Arguments: METHOD PRESET DURATION_S. Prints one JSON line.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benchmarks/

import json
import resource
import sys
import tracemalloc

from speed import load_baselines

from npmdm_cli.bench import bench_config, truncate
from npmdm_cli.study import simulation

method, preset, duration = sys.argv[1], sys.argv[2], float(sys.argv[3])
cfg = bench_config(duration)
ctrl = next(c for c in cfg.controllers if c.label == preset)


def maxrss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


if method == "kernel":
    simulation.run(truncate(simulation.prepare(cfg, ctrl, 1), 10))  # JIT load / compile

    def go(inp):
        return simulation.run(inp)
elif method == "python":
    pl, _ = load_baselines()

    def go(inp):
        return pl.run(inp)
else:
    _, iv = load_baselines()
    inp0 = simulation.prepare(cfg, ctrl, 1)
    atol = iv.pilot_atol(cfg, inp0, duration)

    def go(inp):
        return iv.simulate(cfg, inp, duration, atol=atol)


rss0 = maxrss_mb()
tracemalloc.start()
inp = simulation.prepare(cfg, ctrl, 1)
go(inp)
cur, peak = tracemalloc.get_traced_memory()
tracemalloc.stop()
print(
    json.dumps({"maxrss_before_mb": rss0, "maxrss_mb": maxrss_mb(), "traced_peak_mb": peak / 2**20})
)
