"""Tests of npmdm_cli.analysis.metrics (thesis Eq. 35-36 and the spectral summary)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from npmdm_cli.analysis.metrics import BANDS_HZ, METRIC_COLUMNS, error_metrics, welch_nperseg

FS = 10_000.0
TS = 1.0 / FS
BAND_NAMES = [name for name, _, _ in BANDS_HZ]
NM_METRICS = [c for c in METRIC_COLUMNS if c.endswith("_nm")]

# One sine per band; the 5 Hz line is the strongest by a factor 4 in amplitude.
SINES_HZ_NM = {0.5: 2.0, 5.0: 8.0, 50.0: 1.0, 500.0: 0.5}


def _time(duration_s: float) -> np.ndarray:
    return np.arange(round(duration_s * FS)) / FS


def _sines_m(t: np.ndarray, offset_nm: float = 0.0) -> np.ndarray:
    e_nm = offset_nm + sum(
        a * np.sin(2 * np.pi * f * t + 0.7 * k) for k, (f, a) in enumerate(SINES_HZ_NM.items())
    )
    return e_nm * 1e-9


def test_columns_and_keys_in_order():
    m = error_metrics(np.linspace(-1e-9, 1e-9, 101), TS)
    assert tuple(m) == METRIC_COLUMNS
    assert len(set(METRIC_COLUMNS)) == len(METRIC_COLUMNS)
    assert all(type(v) is float for v in m.values())


def test_sine_rmse_and_max():
    # Whole number of periods: RMSE = A / sqrt(2) exactly (Eq. 35), max = A (Eq. 36).
    amplitude_m = 3e-6
    t = _time(10.0)
    e = amplitude_m * np.sin(2 * np.pi * 2.0 * t + 0.25 * np.pi)  # peak hit at sample 0
    m = error_metrics(e, TS)
    assert m["rmse_nm"] == pytest.approx(amplitude_m * 1e9 / math.sqrt(2), rel=1e-9)
    assert m["max_error_nm"] == pytest.approx(amplitude_m * 1e9, rel=1e-9)
    assert m["mean_error_nm"] == pytest.approx(0.0, abs=1e-6)
    assert m["psd_peak_hz"] == pytest.approx(2.0, abs=FS / welch_nperseg(t.size, FS))


def test_rmse_counts_samples_and_mean_is_signed():
    e = np.array([3.0, -4.0, 0.0, 1.0]) * 1e-9
    m = error_metrics(e, TS)
    assert m["rmse_nm"] == pytest.approx(math.sqrt((9 + 16 + 0 + 1) / 4))
    assert m["max_error_nm"] == pytest.approx(4.0)
    assert m["mean_error_nm"] == pytest.approx(0.0)
    m = error_metrics(np.full(10, -2e-9), TS)
    assert m["mean_error_nm"] == pytest.approx(-2.0)
    assert m["rmse_nm"] == pytest.approx(2.0)


def test_percentiles_match_numpy():
    rng = np.random.default_rng(1)
    e = rng.standard_t(3, size=12_345) * 1e-9
    m = error_metrics(e, TS)
    p95, p99 = np.percentile(np.abs(e * 1e9), [95, 99])
    assert m["p95_abs_error_nm"] == pytest.approx(p95, rel=1e-12)
    assert m["p99_abs_error_nm"] == pytest.approx(p99, rel=1e-12)


@pytest.mark.parametrize("duration_s", [8.0, 20.0])
def test_band_split_of_sum_of_sines(duration_s):
    t = _time(duration_s)
    m = error_metrics(_sines_m(t, offset_nm=5.0), TS)
    for name, (f, a) in zip(BAND_NAMES, SINES_HZ_NM.items(), strict=True):
        lo, hi = next((lo, hi) for n, lo, hi in BANDS_HZ if n == name)
        assert lo <= f < hi
        assert m[name] == pytest.approx(a / math.sqrt(2), rel=0.05), name
    df = FS / welch_nperseg(t.size, FS)
    assert m["psd_peak_hz"] == pytest.approx(5.0, abs=df)
    assert m["mean_error_nm"] == pytest.approx(5.0, rel=1e-3)


@pytest.mark.parametrize(
    "make",
    [
        pytest.param(lambda t, rng: _sines_m(t, offset_nm=-3.0), id="sines+offset"),
        pytest.param(lambda t, rng: 2e-9 * rng.standard_normal(t.size), id="white"),
        pytest.param(
            lambda t, rng: 1e-9 * np.cumsum(rng.standard_normal(t.size)) / 30, id="random-walk"
        ),
    ],
)
def test_band_squares_sum_to_variance(make):
    rng = np.random.default_rng(7)
    e = make(_time(20.0), rng)
    m = error_metrics(e, TS)
    band_power = sum(m[name] ** 2 for name in BAND_NAMES)
    assert band_power == pytest.approx(np.var(e * 1e9), rel=0.03)


def test_welch_nperseg_rule():
    # ~1 Hz resolution at least: smallest power of two >= fs / 1 Hz.
    assert welch_nperseg(100_000, FS) == 16_384
    # Long records: finest power of two keeping >= 8 half-overlapping segments.
    n = 200_000
    nperseg = welch_nperseg(n, FS)
    assert nperseg == 32_768
    assert (n - nperseg) // (nperseg // 2) + 1 >= 8
    # Short records: the whole record.
    assert welch_nperseg(5_000, FS) == 5_000
    assert welch_nperseg(1, FS) == 1
    with pytest.raises(ValueError):
        welch_nperseg(0, FS)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_gives_all_nan(bad):
    e = np.linspace(0, 1e-9, 1000)
    e[500] = bad
    m = error_metrics(e, TS)
    assert tuple(m) == METRIC_COLUMNS
    assert all(math.isnan(v) for v in m.values())


def test_invalid_input_raises():
    with pytest.raises(ValueError, match="empty"):
        error_metrics(np.array([]), TS)
    with pytest.raises(ValueError):
        error_metrics(np.zeros((3, 3)), TS)
    with pytest.raises(ValueError):
        error_metrics(np.zeros(10), 0.0)


@pytest.mark.parametrize("n", [1, 2, 3, 17])
def test_degenerate_records_are_finite(n):
    for e in (np.zeros(n), np.full(n, 1e-9), np.arange(n) * 1e-9):
        m = error_metrics(e, TS)
        assert all(math.isfinite(v) for v in m.values())
    assert error_metrics(np.zeros(n), TS)["psd_peak_hz"] == 0.0


# Errors on a picometre grid up to +-1 um; scale factors are powers of two so that scaling
# is exact in floating point and the PSD argmax cannot flip between near-equal bins.
errors_m = st.lists(st.integers(-1_000_000, 1_000_000), min_size=1, max_size=300).map(
    lambda xs: np.array(xs, dtype=float) * 1e-12
)
scales = st.tuples(st.sampled_from([-1.0, 1.0]), st.integers(-6, 6)).map(
    lambda sk: sk[0] * 2.0 ** sk[1]
)


@settings(max_examples=150, deadline=None)
@given(e=errors_m, k=scales, ts=st.sampled_from([1e-4, 5e-5, 1e-3]))
def test_properties(e, k, ts):
    m = error_metrics(e, ts)
    tol = 1e-9 * (m["max_error_nm"] + 1e-12)
    assert all(math.isfinite(v) for v in m.values())
    assert m["max_error_nm"] + tol >= m["p99_abs_error_nm"]
    assert m["p99_abs_error_nm"] + tol >= m["p95_abs_error_nm"] >= 0.0
    assert m["max_error_nm"] + tol >= m["rmse_nm"] >= 0.0
    assert m["rmse_nm"] + tol >= abs(m["mean_error_nm"])
    assert all(m[name] >= 0.0 for name in BAND_NAMES)
    assert 0.0 <= m["psd_peak_hz"] <= 0.5 / ts

    scaled = error_metrics(k * e, ts)
    for name in NM_METRICS:
        factor = k if name == "mean_error_nm" else abs(k)
        assert scaled[name] == pytest.approx(factor * m[name], rel=1e-9, abs=1e-9 * abs(k))
    assert scaled["psd_peak_hz"] == m["psd_peak_hz"]


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 17, 1_000, 4_097, 16_384, 20_001, 74_999, 140_000])
@pytest.mark.parametrize("ts", [1e-4, 1e-3, 5e-5])
def test_error_psd_is_scipy_welch_bit_for_bit(n, ts):
    """The batched Welch estimate equals scipy.signal.welch's to the last bit."""
    from scipy import signal

    from npmdm_cli.analysis.metrics import error_psd

    rng = np.random.default_rng(n)
    e = rng.standard_normal(n) * 1e-9 + 1e-6 * np.exp(-np.arange(n) / 50.0)
    fs = 1.0 / ts
    nperseg = welch_nperseg(n, fs)
    e_nm = (e - e.mean()) * 1e9
    f0, p0 = signal.welch(
        e_nm, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
        detrend=False, scaling="density",
    )  # fmt: skip
    f1, p1 = error_psd(e, ts)
    assert (f1.dtype, f1.shape, p1.dtype, p1.shape) == (f0.dtype, f0.shape, p0.dtype, p0.shape)
    assert f1.tobytes() == f0.tobytes()
    assert p1.tobytes() == p0.tobytes()
    f1[:] = 0.0  # the caller's copy: the cached frequencies are untouched
    assert error_psd(e, ts)[0].tobytes() == f0.tobytes()


@pytest.mark.parametrize("rows", [*range(1, 41), 63, 64, 127, 128, 129, 136, 255, 256, 257, 1000])
def test_mean_over_rows_is_numpys_mean_bit_for_bit(rows):
    """Welch's mean over segments, in the FFT's layout, is numpy's mean over scipy's."""
    from npmdm_cli.analysis.fast import _mean_rows

    rng = np.random.default_rng(rows)
    a = rng.lognormal(0.0, 8.0, size=(rows, 33)) * rng.choice([0.0, 1.0, 1e-300], size=(rows, 33))
    a[:, 0] = -0.0  # a signed zero sums to +0.0, as numpy's reduction gives it
    want = np.ascontiguousarray(a.T).mean(axis=-1)
    got = _mean_rows(a.copy())
    assert got.tobytes() == want.tobytes()


@pytest.mark.parametrize("n", [1, 2, 7, 100, 4_095, 4_096, 4_097, 10_007, 139_999, 140_000])
@pytest.mark.parametrize("kind", ["normal", "transient", "ties", "sine"])
def test_fast_percentiles_are_numpy_bit_for_bit(n, kind):
    from npmdm_cli.analysis.fast import percentiles

    rng = np.random.default_rng(n)
    t = np.arange(n)
    a = {
        "normal": rng.standard_normal(n),
        "transient": rng.standard_normal(n) + 1e3 * np.exp(-t / 30.0),
        "ties": np.round(rng.standard_normal(n), 1),
        "sine": np.sin(2 * np.pi * t / 997.0),
    }[kind]
    a = np.abs(a) * 1e9
    before = a.copy()
    for q in [(95.0, 99.0), (50.0,), (0.0, 100.0), (99.9,), (1.0, 99.99), (95.0, 99.0, 100.0)]:
        got, want = percentiles(a, q), np.percentile(a, q)
        assert got.dtype == want.dtype and got.tobytes() == want.tobytes(), q
        mine = a.copy()
        got = percentiles(mine, q, overwrite_input=True)  # mine is reordered
        assert got.dtype == want.dtype and got.tobytes() == want.tobytes(), q
        assert np.sort(mine).tobytes() == np.sort(a).tobytes()
    assert a.tobytes() == before.tobytes()  # the input is not reordered
