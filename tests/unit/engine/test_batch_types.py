"""The batch calls the serial kernel with the serial run's numba types: nothing more to compile."""

from __future__ import annotations

import numba

from npmdm_cli.bench import bench_config
from npmdm_cli.engine import inputs as I
from npmdm_cli.engine.batch import one_run
from npmdm_cli.study import simulation


def _types(value):
    if isinstance(value, tuple):
        return tuple(_types(v) for v in value)
    return numba.typeof(value)


def test_a_batch_run_has_the_types_of_a_serial_run() -> None:
    cfg = bench_config(0.05)
    prepared = [simulation.prepare(cfg, ctrl, 1) for ctrl in cfg.controllers[:3]]
    batch, e_out, _ = simulation.batch_args(prepared)
    for j, p in enumerate(prepared):
        inp, out = one_run(batch, e_out, j)
        assert _types(inp) == _types(p.kernel)
        assert _types(out) == _types(I.outputs(p.n_steps, p.n_features, 0))
