"""A streamed run (signals, kernel and metrics in chunks) against the same run held whole.

The thresholds are lowered so that a 2 s run is streamed in uneven chunks: the kernel's
samples, final weights and traces must be bit-identical, the metrics those of
error_metrics (exact, or within the streamed estimators' stated error).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.analysis.metrics import PERCENTILE_RELATIVE_ERROR, error_metrics
from npmdm_cli.config import limits
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study import simulation as S
from npmdm_cli.study.packing import SignalChunks, signals
from npmdm_cli.util import run_size

BASE = {
    "name": "stream",
    "duration_s": 2.0,
    "sensor": {"noise_std_m": 1e-9},
    "dob": {"kind": "classical"},
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 1.0},
    "controllers": ["pi_sfc"],
}


def _cfg(**extra) -> ExperimentConfig:
    return ExperimentConfig(**{**BASE, **extra})


@pytest.fixture
def small_chunks(monkeypatch):
    """Stream every run over 1000 samples, in chunks of 1777 (not a divisor of anything)."""
    monkeypatch.setattr(S, "STREAM_ABOVE_SAMPLES", 1000)
    monkeypatch.setattr(S, "CHUNK_SAMPLES", 1777)


@pytest.mark.parametrize(
    "reference",
    [
        BASE["reference"],
        {"kind": "multi_step", "waypoints_m": [1e-6, 0.0, 2e-6], "dwell_s": 0.4, "v_max_m_s": 1e-3},
        {"kind": "double_step", "height_m": 1e-6, "dwell_s": 0.4, "v_max_m_s": 1e-3},
    ],
    ids=["sine", "multi_step", "double_step"],
)
@pytest.mark.parametrize("tau_c", [0.0, 2e-3], ids=["white", "gauss_markov"])
def test_signal_chunks_are_the_whole_signals(reference, tau_c):
    cfg = _cfg(reference=reference, sensor={"noise_std_m": 1e-9, "correlation_time_s": tau_c})
    whole = signals(cfg, 7)
    chunks = SignalChunks(cfg, 7)
    parts = [chunks.take(k) for k in (1, 1000, 12345, 19999, 20000, 25000)]
    for name in whole._fields:
        got = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_array_equal(got, getattr(whole, name), err_msg=name)


FAST = {"reference": {"kind": "sine", "amplitude_m": 1e-4, "frequency_hz": 20.0}}
CASES = {
    "pi_sfc": {},
    "dfmrac": {"controllers": ["dfmrac"]},  # the derivative-free law's W(t - tau) history
    "new_mrac_delays": {
        "controllers": ["new_mrac"],
        "sensor": {"noise_std_m": 1e-9, "delay_samples": 3},
        "plant": {"input_delay_samples": 2},
    },
    "snr_dob": {"controllers": ["dfmrac_un"], "dob": {"kind": "snr"}},
    # a 0.1 mm 20 Hz sine: u clipped in every period, x_I held or corrected
    "clamp": {"controllers": [{"preset": "pi_sfc", "anti_windup": {"kind": "clamp"}}], **FAST},
    "back_calculation": {
        "controllers": [{"preset": "dfmrac", "anti_windup": {"kind": "back_calculation"}}],
        **FAST,
    },
    "lugre": {
        "controllers": ["old_mrac"],
        "plant": {"friction_model": "lugre", "friction": {"static_N": 3.0}},
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 0.5},
    },
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_streamed_run_is_the_whole_run(case, monkeypatch):
    cfg = _cfg(**CASES[case])
    ctrl = cfg.controllers[0]
    whole = S.run(S.prepare(cfg, ctrl, 3), trace_every=7)
    monkeypatch.setattr(S, "STREAM_ABOVE_SAMPLES", 1000)
    monkeypatch.setattr(S, "CHUNK_SAMPLES", 1777)
    inputs = S.prepare(cfg, ctrl, 3)
    assert inputs.chunks is not None and inputs.n_steps == whole.e.size
    got = S.run(inputs, trace_every=7)
    assert (got.status, got.samples_done) == (whole.status, whole.samples_done)
    np.testing.assert_array_equal(got.w_final, whole.w_final)
    assert got.w_norm_max == whole.w_norm_max
    assert got.saturation_fraction == whole.saturation_fraction
    assert (whole.saturation_fraction > 0.0) == (case in ("clamp", "back_calculation"))
    assert got.traces.keys() == whole.traces.keys()
    for name, trace in whole.traces.items():
        np.testing.assert_array_equal(got.traces[name], trace, err_msg=name)
    sl = S.window_slice(whole.e.size, cfg.sample_time_s, cfg.metrics.window_s)
    exact = error_metrics(whole.e[sl], cfg.sample_time_s)
    assert got.window_samples == sl.stop - sl.start
    for key, value in exact.items():
        if key.startswith("p9"):
            assert abs(got.metrics[key] / value - 1.0) <= PERCENTILE_RELATIVE_ERROR
        elif key == "psd_peak_hz":
            assert got.metrics[key] == value
        else:
            assert got.metrics[key] == pytest.approx(value, rel=1e-9, abs=1e-9)


def test_a_streamed_run_that_diverges_has_nan_metrics(small_chunks):
    # a 3 N push takes the stage past the 2 um bound within a few samples, inside the window
    cfg = _cfg(plant={"position_bound_m": 2e-6, "external_force_N": 3.0}, duration_s=2.0)
    cfg = cfg.model_copy(
        update={"metrics": cfg.metrics.model_copy(update={"window_s": (0.0, None)})}
    )
    out = S.run(S.prepare(cfg, cfg.controllers[0], 1))
    assert out.status != 0 and 0 < out.samples_done < 20000
    assert out.metrics and all(math.isnan(v) for v in out.metrics.values())


def test_run_batch_streams_the_long_runs_and_keeps_the_order(small_chunks):
    long_cfg, short_cfg = _cfg(), _cfg(duration_s=0.05)
    inputs = [
        S.prepare(short_cfg, short_cfg.controllers[0], 1),
        S.prepare(long_cfg, long_cfg.controllers[0], 2),
        S.prepare(short_cfg, short_cfg.controllers[0], 3),
    ]
    assert [i.chunks is not None for i in inputs] == [False, True, False]
    outs = S.run_batch(inputs)
    assert outs[1].metrics and outs[1].e.size == 0
    for j in (0, 2):
        assert outs[j].metrics is None
        np.testing.assert_array_equal(outs[j].e, S.run(inputs[j]).e)


def test_scenario_runs_are_never_streamed(small_chunks):
    cfg = _cfg(
        scenario={"events": [{"kind": "plant", "at_s": 1.0, "parameter": "mass_kg", "value": 2.0}]}
    )
    assert not S.streamed(cfg)


def test_memory_of_a_streamed_run_does_not_grow_with_its_duration():
    hour = run_size.run_memory_bytes(3600.0, 1e-4)
    assert hour == run_size.run_memory_bytes(36_000.0, 1e-4)
    assert hour < run_size.run_memory_bytes(run_size.STREAM_ABOVE_SAMPLES * 1e-4, 1e-4)
    assert S.STREAM_ABOVE_SAMPLES == run_size.STREAM_ABOVE_SAMPLES


def test_an_hour_at_10_khz_validates():
    cfg = _cfg(duration_s=3600.0)
    assert S.streamed(cfg)


def test_traces_over_the_budget_are_refused_before_the_run(monkeypatch):
    cfg = _cfg()
    inputs = S.prepare(cfg, cfg.controllers[0], 1)
    monkeypatch.setattr(limits, "RUN_MEMORY_BUDGET_BYTES", 1_000_000)  # 20000 x 18 x 8 > 1 MB
    with pytest.raises(ValueError, match=r"traces of 20000 samples every 1 need .* GiB"):
        S.run(inputs, trace_every=1)
    assert S.run(inputs, trace_every=100).traces  # 200 rows fit
