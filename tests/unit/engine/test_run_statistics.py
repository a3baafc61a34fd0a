"""The kernel's two run statistics against a saved trace: saturation count and weight norm.

``saturation_fraction`` counts the samples of the metrics window where the actuator limits
clipped ``u`` (the traced ``u`` then sits on a limit); ``w_norm_max`` is the largest
Euclidean norm of the traced weights. Both reach runs.csv through the run's row.
"""

from __future__ import annotations

import numpy as np
import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study import simulation as S
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.rows import execute

#: A 0.1 mm step from rest: u rides its upper limit for the first ~5 ms, then lets go.
STEP = {
    "duration_s": 0.03,
    "sensor": {"noise_std_m": 1e-9},
    "dob": {"kind": "classical"},
    "reference": {"kind": "constant", "value_m": 1e-4},
    "metrics": {"window_s": (0.002, 0.025)},
}
#: A 100 nm sine: far from the limits.
SINE = {**STEP, "reference": {"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 1.0}}


def _traced(extra: dict, controller: str) -> tuple[ExperimentConfig, S.RunOutput]:
    cfg = ExperimentConfig(**{**extra, "controllers": [controller]})
    return cfg, S.run(S.prepare(cfg, cfg.controllers[0], 4), trace_every=1)


def _clipped_in_window(cfg: ExperimentConfig, out: S.RunOutput) -> tuple[int, int]:
    """Clipped samples of the trace inside the window, and the window's length."""
    lo, hi = cfg.plant.saturation
    u = out.traces["u"]
    sl = S.window_slice(u.size, cfg.sample_time_s, cfg.metrics.window_s)
    return int(((u[sl] == lo) | (u[sl] == hi)).sum()), sl.stop - sl.start


@pytest.mark.parametrize("controller", ["pi_sfc", "dfmrac", "new_mrac"])
def test_saturation_fraction_is_the_traced_count(controller):
    cfg, out = _traced(STEP, controller)
    n_clipped, n_window = _clipped_in_window(cfg, out)
    assert 0 < n_clipped < n_window
    assert out.saturation_fraction == n_clipped / n_window
    u = out.traces["u"]  # clipped before the window too: the window's bounds count
    assert (u[:20] == cfg.plant.saturation[1]).all()


@pytest.mark.parametrize("controller", ["pi_sfc", "dfmrac"])
def test_no_saturation_gives_zero(controller):
    cfg, out = _traced(SINE, controller)
    assert _clipped_in_window(cfg, out)[0] == 0
    assert out.saturation_fraction == 0.0


@pytest.mark.parametrize("controller", ["dfmrac", "new_mrac", "proj_mrac"])
def test_w_norm_max_is_the_largest_traced_weight_norm(controller):
    _, out = _traced(STEP, controller)
    norms = np.sqrt((out.traces["W"] ** 2).sum(axis=1))
    assert norms.max() > 0.0
    assert out.w_norm_max == pytest.approx(norms.max(), rel=1e-14)
    assert out.w_norm_max > np.linalg.norm(out.traces["W"][0])  # the weights moved


def test_w_norm_max_is_zero_without_a_law():
    assert _traced(STEP, "pi_sfc")[1].w_norm_max == 0.0


def test_the_batch_and_a_streamed_run_give_the_same_statistics(monkeypatch):
    cfg = ExperimentConfig(**{**STEP, "controllers": ["pi_sfc", "dfmrac"]})
    inputs = [S.prepare(cfg, c, 4) for c in cfg.controllers]
    serial = [S.run(i) for i in inputs]
    for a, b in zip(serial, S.run_batch(inputs), strict=True):
        assert (a.saturation_fraction, a.w_norm_max) == (b.saturation_fraction, b.w_norm_max)
    monkeypatch.setattr(S, "STREAM_ABOVE_SAMPLES", 100)
    monkeypatch.setattr(S, "CHUNK_SAMPLES", 37)  # chunks across the window's bounds
    for ctrl, whole in zip(cfg.controllers, serial, strict=True):
        inp = S.prepare(cfg, ctrl, 4)
        assert inp.chunks is not None
        got = S.run(inp)
        assert (got.saturation_fraction, got.w_norm_max) == (
            whole.saturation_fraction,
            whole.w_norm_max,
        )


def test_a_diverged_run_counts_the_window_it_reached():
    # the step's overshoot passes a bound 5 % above it, after u has been clipped
    extra = {**STEP, "plant": {"position_bound_m": 1.05e-4}}
    extra["metrics"] = {"window_s": (0.0, None)}
    cfg, out = _traced(extra, "pi_sfc")
    assert out.status != 0 and 0 < out.samples_done < 200
    n_clipped = int(np.isin(out.traces["u"], cfg.plant.saturation).sum())
    assert n_clipped > 0
    assert out.saturation_fraction == n_clipped / out.samples_done


def test_the_statistics_are_runs_csv_columns():
    cfg = ExperimentConfig(**{**STEP, "controllers": ["dfmrac"]})
    ctrl = cfg.controllers[0]
    run_ = Run("k", "e", ctrl.label, {}, cfg, ctrl, 4)
    row = execute(run_)
    out = S.run(S.prepare(cfg, cfg.controllers[0], 4))
    assert row["status"] == "ok"
    assert row["saturation_fraction"] == out.saturation_fraction > 0.0
    assert row["w_norm_max"] == out.w_norm_max > 0.0
