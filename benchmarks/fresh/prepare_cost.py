"""Mean and best wall time of simulation.prepare (2 s run), see costs.prepare_cost.

Arguments: PRESET N. Prints one JSON line.
"""

import json
import sys
import time

from npmdm_cli.bench import bench_config
from npmdm_cli.study.simulation import prepare

cfg = bench_config(2.0)
ctrl = next(c for c in cfg.controllers if c.label == sys.argv[1])
n = int(sys.argv[2])
prepare(cfg, ctrl, 0)
ts = []
for i in range(n):
    t0 = time.perf_counter()
    prepare(cfg, ctrl, i)
    ts.append(time.perf_counter() - t0)
print(json.dumps({"mean_s": sum(ts) / n, "best_s": min(ts)}))
