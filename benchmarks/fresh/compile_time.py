# ruff: noqa: E402 - the imports are what is timed
"""JIT compile time of the kernel and the batch, in this fresh process (see costs.compile_times).

Arguments: PRESET WITH_BATCH(0|1). Prints one JSON line.
"""

import json
import sys
import time

t0 = time.perf_counter()
import numba  # noqa: F401

t1 = time.perf_counter()
from npmdm_cli.bench import bench_config
from npmdm_cli.engine.batch import simulate_batch
from npmdm_cli.study import simulation
from npmdm_cli.study.simulation import batch_args

t2 = time.perf_counter()
cfg = bench_config(0.05)
ctrl = next(c for c in cfg.controllers if c.label == sys.argv[1])
inp = simulation.prepare(cfg, ctrl, 1)
t3 = time.perf_counter()
simulation.run(inp)
t4 = time.perf_counter()
simulation.run(inp)
t5 = time.perf_counter()
out = {
    "import_numba_s": t1 - t0,
    "import_package_s": t2 - t1,
    "first_run_s": t4 - t3,
    "steady_run_s": t5 - t4,
}
if sys.argv[2] == "1":
    args = batch_args([inp, inp])
    t6 = time.perf_counter()
    simulate_batch(*args)
    t7 = time.perf_counter()
    simulate_batch(*args)
    t8 = time.perf_counter()
    out.update(batch_first_s=t7 - t6, batch_steady_s=t8 - t7)
print(json.dumps(out))
