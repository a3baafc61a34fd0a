"""The memo of per-run inputs: bounded, and runs never share arrays."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npmdm_cli.study import packing as P
from npmdm_cli.study import simulation as S
from npmdm_cli.study.designs import make_design
from npmdm_cli.study.experiment import build_runs
from npmdm_cli.util.memo import Memo

CONFIG = Path(__file__).resolve().parents[3] / "configs" / "sine_sweep.yaml"


def test_memo_is_bounded_lru_and_does_not_store_failures():
    m: Memo[int] = Memo(2)
    assert m.get("a", lambda: 1) == 1 and m.get("b", lambda: 2) == 2
    assert m.get("a", lambda: 99) == 1  # hit; "b" is now the least recently used
    assert m.get("c", lambda: 3) == 3  # evicts "b"
    assert m.get("b", lambda: 22) == 22 and (m.hits, m.misses) == (1, 4)
    with pytest.raises(ZeroDivisionError):
        m.get("d", lambda: 1 // 0)
    assert m.get("d", lambda: 4) == 4


def _arrays(x, out):
    if hasattr(x, "_fields"):
        for f in x._fields:
            _arrays(getattr(x, f), out)
    elif isinstance(x, np.ndarray):
        out.append(x)
    return out


def test_memoized_inputs_equal_fresh_ones_and_the_kernel_leaves_them_unchanged():
    """Memoized inputs are the fresh ones bit for bit; filters are copies per run; the
    signals are shared, and running the kernel (serial and batch) does not change them."""
    _, _, runs, _ = build_runs(CONFIG, None)
    r = runs[0]
    for memo in (P._REFERENCES, P._NOISE, P._FILTERS, P._SUBSTEPS, P._REFERENCE_MODELS):
        memo.clear()
    fresh = S.prepare(r.scenario, r.ctrl, r.noise_seed).kernel
    again_inputs = S.prepare(r.scenario, r.ctrl, r.noise_seed)
    again = again_inputs.kernel
    assert P._REFERENCES.hits == P._NOISE.hits == P._FILTERS.hits == 1
    a, b = _arrays(fresh, []), _arrays(again, [])
    assert len(a) == len(b) > 0
    for x, y in zip(a, b, strict=True):
        assert x.tobytes() == y.tobytes() and x.flags.writeable
        assert (x.flags.c_contiguous, x.flags.f_contiguous) == (
            y.flags.c_contiguous,
            y.flags.f_contiguous,
        )
    shared = {id(x) for x in _arrays(fresh.signals, [])}
    for x, y in zip(a, b, strict=True):
        assert (x is y) == (id(x) in shared)  # only the signals are shared
        assert x is y or x.size == 0 or not np.shares_memory(x, y)

    n = fresh.signals.r.shape[0]
    ts = r.scenario.sample_time_s
    sensor = r.scenario.sensor
    want = (
        *P._reference_arrays(r.scenario, ts, n),
        P._noise(r.noise_seed, n, sensor.noise_std_m, ts, sensor.correlation_time_s),
    )
    S.run(again_inputs, trace_every=10)
    S.run_batch([again_inputs, S.prepare(r.scenario, runs[1].ctrl, r.noise_seed)])
    for x, y in zip(fresh.signals, want, strict=True):
        assert x.tobytes() == y.tobytes()

    other = next(q for q in runs if q.swept != r.swept)  # another amplitude: another reference
    r_other = S.prepare(other.scenario, other.ctrl, other.noise_seed).kernel.signals.r
    assert not np.array_equal(r_other, fresh.signals.r)


def test_memoized_sine_substeps_and_reference_model_equal_direct_computations():
    """The sine's shared sin/cos, the RK4 substeps and the sampled reference model from the
    memo equal what the unmemoized functions compute, for every amplitude of the sweep."""
    _, _, runs, _ = build_runs(CONFIG, None)
    for memo in (P._UNIT_SINES, P._REFERENCES, P._SUBSTEPS, P._REFERENCE_MODELS):
        memo.clear()
    seen = set()
    for r in runs:
        cfg = r.scenario
        amp = cfg.reference.amplitude_m
        if amp in seen:
            continue
        seen.add(amp)
        k = S.prepare(cfg, r.ctrl, r.noise_seed).kernel
        ts = cfg.sample_time_s
        t = np.arange(k.signals.r.shape[0]) * ts
        for x, y in zip(k.signals[:3], P.reference_signals(cfg, t), strict=True):
            assert x.tobytes() == np.ascontiguousarray(y).tobytes()
        true = cfg.plant.resolved()
        assert k.run["substeps"] == P.required_substeps(
            true, P.sign_code(cfg.plant.sign), cfg.plant.k_atg, ts
        )
        design = make_design(cfg)
        am, bm = P.sampled_reference_model(design, cfg.design.resolved(), ts, cfg.feedforward)
        assert k.model.am_d.tobytes() == am.tobytes() and k.model.bm_d.tobytes() == bm.tobytes()
    assert P._UNIT_SINES.misses == 1 and P._UNIT_SINES.hits == len(seen) - 1
    assert P._SUBSTEPS.misses == 1 and P._REFERENCE_MODELS.misses == 1
    a = S.prepare(runs[0].scenario, runs[0].ctrl, runs[0].noise_seed).kernel.model
    b = S.prepare(runs[1].scenario, runs[1].ctrl, runs[1].noise_seed).kernel.model
    assert not np.shares_memory(a.am_d, b.am_d)  # each run its own copy
