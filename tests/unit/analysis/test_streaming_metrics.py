"""The streamed metrics of a long run against the whole-record ones (error_metrics).

RMSE (Eq. 35), max (Eq. 36) and mean are exact up to rounding; the percentiles within
PERCENTILE_RELATIVE_ERROR; the Welch spectrum the same as error_psd's up to rounding.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.analysis.metrics import (
    MAX_NPERSEG,
    METRIC_COLUMNS,
    PERCENTILE_RELATIVE_ERROR,
    StreamingMetrics,
    error_metrics,
    error_psd,
    welch_nperseg,
)

TS = 1e-4


def _streamed(e: np.ndarray, sizes: tuple[int, ...] = (1, 999, 40_000, 7)) -> StreamingMetrics:
    acc = StreamingMetrics(e.size, TS)
    i, j = 0, 0
    while i < e.size:  # uneven chunks, cycling through sizes
        acc.update(e[i : i + sizes[j % len(sizes)]])
        i += sizes[j % len(sizes)]
        j += 1
    return acc


def _errors(seed: int, n: int, offset_nm: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * TS
    e_nm = offset_nm + rng.standard_normal(n) + 0.4 * np.sin(2 * np.pi * 37.0 * t)
    return e_nm * 1e-9


@pytest.mark.parametrize("offset_nm", [0.0, 0.3, 500.0], ids=["zero", "small", "large"])
def test_streamed_metrics_match_the_whole_record(offset_nm):
    e = _errors(3, 200_000, offset_nm)
    exact = error_metrics(e, TS)
    got = _streamed(e).result()
    assert tuple(got) == METRIC_COLUMNS
    for key in ("rmse_nm", "max_error_nm"):
        assert got[key] == pytest.approx(exact[key], rel=1e-13)
    assert got["mean_error_nm"] == pytest.approx(exact["mean_error_nm"], rel=1e-11, abs=1e-15)
    for key in ("p95_abs_error_nm", "p99_abs_error_nm"):
        assert abs(got[key] / exact[key] - 1.0) <= PERCENTILE_RELATIVE_ERROR
    assert got["psd_peak_hz"] == exact["psd_peak_hz"]
    for key in METRIC_COLUMNS:
        if key.startswith("rms_"):  # the mean removed after the fact: 1e-9 of the band
            assert got[key] == pytest.approx(exact[key], rel=1e-9, abs=1e-9 * exact["rmse_nm"])


def test_streamed_psd_is_error_psd():
    e = _errors(5, 100_000, 2.0)
    f_exact, p_exact = error_psd(e, TS)
    f, p = _streamed(e).psd()
    np.testing.assert_array_equal(f, f_exact)
    np.testing.assert_allclose(p, p_exact, rtol=1e-9, atol=1e-12 * p_exact.max())


@pytest.mark.parametrize(
    "draw",
    [
        lambda rng, n: rng.standard_normal(n),
        lambda rng, n: rng.standard_cauchy(n),  # heavy tails: percentiles far from max
        lambda rng, n: np.where(rng.random(n) < 0.97, 0.0, rng.standard_normal(n)),  # zeros
        lambda rng, n: rng.exponential(1e-6, n),  # sub-femtometre errors
    ],
    ids=["normal", "cauchy", "mostly_zero", "tiny"],
)
def test_streamed_percentiles_within_the_stated_error(draw):
    rng = np.random.default_rng(11)
    e = draw(rng, 50_001) * 1e-9
    exact = np.percentile(np.abs(e) * 1e9, [95.0, 99.0])
    got = _streamed(e).result()
    for value, ref in zip((got["p95_abs_error_nm"], got["p99_abs_error_nm"]), exact, strict=True):
        if ref == 0.0:
            assert value == 0.0
        else:
            assert abs(value / ref - 1.0) <= PERCENTILE_RELATIVE_ERROR


def test_streamed_percentiles_are_not_exact_by_accident():
    """The sketch does round: a value between two bin edges comes back moved (so the
    bound of the test above is what is tested, not an exact copy)."""
    e = np.full(1000, 1.2345678e-9)
    got = _streamed(e).result()["p95_abs_error_nm"]
    assert got != 1.2345678
    assert abs(got / 1.2345678 - 1.0) <= PERCENTILE_RELATIVE_ERROR


def test_a_nonfinite_sample_makes_every_metric_nan():
    e = _errors(1, 20_000, 0.0)
    e[12_345] = np.inf
    got = _streamed(e).result()
    assert all(math.isnan(v) for v in got.values())


def test_an_empty_window_is_an_error():
    acc = StreamingMetrics(10, TS)
    acc.update(np.zeros(0))
    with pytest.raises(ValueError, match="no samples"):
        acc.result()


def test_welch_segment_capped_only_for_long_records():
    fs = 1.0 / TS
    assert MAX_NPERSEG == 1 << 19
    assert welch_nperseg(3_000_000, fs) == 1 << 19  # the longest shipped run: the rule's
    assert welch_nperseg(int(4.5 * 2**20) - 1, fs) == 1 << 19  # the rule's, below the cap
    assert welch_nperseg(int(4.5 * 2**20), fs) == MAX_NPERSEG  # the rule would give 2**20
    assert welch_nperseg(36_000_000, fs) == MAX_NPERSEG
    assert welch_nperseg(20_000, fs) == 1 << 14  # short records: 1 Hz resolution as before
