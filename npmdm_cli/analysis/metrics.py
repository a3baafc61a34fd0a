"""Tracking-error metrics (thesis Section 1.4.8, Eq. 35-36, plus spectral summaries).

The thesis judges every controller by two numbers computed from the tracking error
``e = r - x1``: the root mean square error (RMSE, Eq. 35) and the maximum absolute error
(Eq. 36). Objective 4 of Section 1.2 wishes for "other methods to analyze the error"; this
module adds the signed mean, the 95th / 99th percentiles of ``|e|`` and a spectral summary
from a Welch power spectral density (PSD): the frequency of the strongest spectral line and
the RMS content of four frequency bands.

All inputs are in SI units (metres, seconds); all outputs are in nanometres or hertz, the
units of the thesis's tables.
"""

from __future__ import annotations

import math

import numpy as np

from npmdm_cli.analysis.fast import percentiles, psd_window_and_transform, scratch, welch

__all__ = [
    "BANDS_HZ",
    "METRIC_COLUMNS",
    "METRIC_LABELS",
    "METRIC_TITLES",
    "PERCENTILE_RELATIVE_ERROR",
    "StreamingMetrics",
    "error_metrics",
    "error_psd",
    "welch_nperseg",
]

M_TO_NM = 1e9
"""Conversion factor from metres to nanometres."""

BANDS_HZ: tuple[tuple[str, float, float], ...] = (
    ("rms_below_1hz_nm", 0.0, 1.0),
    ("rms_1_10hz_nm", 1.0, 10.0),
    ("rms_10_100hz_nm", 10.0, 100.0),
    ("rms_above_100hz_nm", 100.0, math.inf),
)
"""Band-RMS metric names with their half-open frequency intervals ``[lo, hi)`` in Hz.

The DC bin belongs to the lowest band and the Nyquist bin to the highest, so the bands
partition the one-sided spectrum.
"""

METRIC_COLUMNS: tuple[str, ...] = (
    "rmse_nm",
    "max_error_nm",
    "mean_error_nm",
    "p95_abs_error_nm",
    "p99_abs_error_nm",
    "psd_peak_hz",
    *(name for name, _, _ in BANDS_HZ),
)
"""Keys returned by :func:`error_metrics`, in a stable order (use it for CSV columns)."""

METRIC_LABELS: dict[str, str] = {"max_error_nm": "max error (nm)", "rmse_nm": "RMSE (nm)"}
"""Axis and legend labels of the thesis's two metrics (plots, comparison figures)."""

METRIC_TITLES: dict[str, str] = {
    "max_error_nm": "Maximum error (nm), Eq. (36)",
    "rmse_nm": "RMSE (nm), Eq. (35)",
}
"""Table titles of the thesis's two metrics, with the equation that defines each."""

_TARGET_RESOLUTION_HZ = 1.0
_MIN_SEGMENTS = 8
#: Longest Welch segment chosen for a long record: 2**19 samples (0.019 Hz at 10 kHz). It
#: bounds the memory of a streamed spectrum; every record up to 4.5 * 2**20 samples
#: (470 s at 10 kHz) gets its segment from the rule below unchanged.
MAX_NPERSEG = 1 << 19


def welch_nperseg(n_samples: int, sample_rate_hz: float) -> int:
    """Choose the Welch segment length used by :func:`error_psd`.

    The rule, with 50 % overlapping Hann segments:

    1. ``p_res`` is the smallest power of two whose resolution ``fs / p_res`` is 1 Hz or
       finer (so the 1 Hz band edge is resolved at all);
    2. ``p_seg`` is the largest power of two for which the record still yields at least
       8 segments (``n >= 4.5 * p_seg``), i.e. the finest resolution the record affords
       with an 8-fold averaged estimate;
    3. ``nperseg = min(n, max(p_res, min(p_seg, MAX_NPERSEG)))``.

    Long records therefore get a resolution finer than 1 Hz (which matters for the sub-1 Hz
    band: the thesis's sine references run at 0.2-2 Hz), while records too short for
    8 segments of ~1 Hz resolution keep the ~1 Hz resolution with fewer segments, down to a
    single periodogram of the whole record. :data:`MAX_NPERSEG` caps the segment of a long
    record (more segments averaged instead of a finer resolution), so that its spectrum
    can be accumulated in constant memory (:class:`StreamingMetrics`).

    Parameters
    ----------
    n_samples : int
        Number of samples in the record (>= 1).
    sample_rate_hz : float
        Sampling rate ``fs`` in Hz (> 0).

    Returns
    -------
    int
        Segment length in samples, ``1 <= nperseg <= n_samples``.
    """
    if n_samples < 1:
        raise ValueError(f"n_samples must be >= 1, got {n_samples}")
    if not (math.isfinite(sample_rate_hz) and sample_rate_hz > 0):
        raise ValueError(f"sample_rate_hz must be positive and finite, got {sample_rate_hz}")
    p_res = 1 << max(0, math.ceil(math.log2(sample_rate_hz / _TARGET_RESOLUTION_HZ)))
    max_seg = n_samples / (0.5 * (_MIN_SEGMENTS + 1))  # n >= (K + 1) / 2 * nperseg
    p_seg = 1 << math.floor(math.log2(max_seg)) if max_seg >= 1 else 1
    return int(min(n_samples, max(p_res, min(p_seg, MAX_NPERSEG))))


def _validate(e_m: np.ndarray, sample_time_s: float) -> np.ndarray:
    e = np.asarray(e_m, dtype=float)
    if e.ndim != 1:
        raise ValueError(f"e_m must be one-dimensional, got shape {e.shape}")
    if e.size == 0:
        raise ValueError("e_m is empty: the evaluation window contains no samples")
    if not (math.isfinite(sample_time_s) and sample_time_s > 0):
        raise ValueError(f"sample_time_s must be positive and finite, got {sample_time_s}")
    return e


def error_psd(e_m: np.ndarray, sample_time_s: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD of the mean-removed tracking error, in nm^2/Hz.

    The global mean is removed first and Welch's per-segment detrending is disabled, so
    content slower than one segment is kept (leaking into the lowest bins) instead of being
    subtracted segment by segment. Hann window, segment length from
    :func:`welch_nperseg`, 50 % overlap, ``scaling="density"``.

    With this setup ``sum(psd) * df`` equals the window-weighted mean square of the
    segments exactly; for a stationary error it estimates the variance of ``e``. For a
    strongly non-stationary error (a transient at the start of the window) the Hann
    weighting of the segment ends makes it a biased estimate.

    Parameters
    ----------
    e_m : numpy.ndarray
        Tracking error ``e = r - x1`` in metres, 1-D, uniformly sampled, all finite.
    sample_time_s : float
        Sample time in seconds.

    Returns
    -------
    freq_hz : numpy.ndarray
        Frequencies ``k * fs / nperseg`` in Hz, from 0 to Nyquist.
    psd_nm2_per_hz : numpy.ndarray
        One-sided PSD in nm^2/Hz.
    """
    e = _validate(e_m, sample_time_s)
    fs = 1.0 / sample_time_s
    e_nm = np.subtract(e, e.mean(), out=scratch("psd_input", e.shape))
    np.multiply(e_nm, M_TO_NM, out=e_nm)  # (e - mean) * 1e9, in place
    return welch(e_nm, fs, welch_nperseg(e.size, fs))


def error_metrics(e_m: np.ndarray, sample_time_s: float) -> dict[str, float]:
    """Tracking-error metrics of one run over its evaluation window.

    Parameters
    ----------
    e_m : numpy.ndarray
        Tracking error ``e_i = r_i - x_{1,i}`` in metres over the evaluation window
        (the caller slices the window), 1-D, uniformly sampled.
    sample_time_s : float
        Sample time in seconds (> 0).

    Returns
    -------
    dict[str, float]
        Keys in the order of :data:`METRIC_COLUMNS`, values as Python floats:

        ``rmse_nm``
            Eq. 35, ``sqrt(sum_i e_i^2 / N)`` with ``N`` the number of samples.
        ``max_error_nm``
            Eq. 36, ``max_i |e_i|``.
        ``mean_error_nm``
            Signed mean of ``e`` (a positive value means the stage lags below the
            reference on average).
        ``p95_abs_error_nm``, ``p99_abs_error_nm``
            95th / 99th percentiles of ``|e|`` (numpy's default linear interpolation).
        ``psd_peak_hz``
            Frequency of the largest value of the Welch PSD (:func:`error_psd`)
            excluding the DC bin; resolution ``fs / nperseg`` (:func:`welch_nperseg`).
            0.0 when it is undefined (a single-sample record or a constant error, whose
            mean-removed spectrum is identically zero).
        ``rms_below_1hz_nm``, ``rms_1_10hz_nm``, ``rms_10_100hz_nm``, ``rms_above_100hz_nm``
            ``sqrt(sum(psd[band]) * df)`` over the half-open bands of :data:`BANDS_HZ`
            (rectangle rule on the Welch bins, DC in the lowest band, Nyquist in the
            highest). Their squares sum to the window-weighted variance estimate of
            :func:`error_psd`, i.e. to ``var(e)`` within a few percent for a stationary
            error; the mean is excluded (see ``mean_error_nm``), so
            ``rmse^2 ~= mean^2 + sum(band^2)``. Spectral content below ``df`` is not
            resolved: it lands in the lowest band.

        If ``e_m`` contains any non-finite value, every metric is NaN (the caller marks the
        run failed); otherwise every metric is finite.

    Raises
    ------
    ValueError
        If ``e_m`` is empty or not 1-D, or ``sample_time_s`` is not positive and finite.

    Notes
    -----
    Eq. 35 and 36 of the thesis index ``i = 1..N`` and ``i = 0..N`` respectively; both are
    read here as "over all samples of the evaluation window".
    """
    e = _validate(e_m, sample_time_s)

    # e * 1e9 and |e * 1e9| in per-thread scratch arrays (fresh large arrays cost page faults)
    e_nm = np.multiply(e, M_TO_NM, out=scratch("e_nm", e.shape))
    mean_nm = float(e_nm.mean())  # NaN if any e is NaN, inf or NaN if any is infinite
    if not math.isfinite(mean_nm) and not np.all(np.isfinite(e)):  # no pass of its own
        return dict.fromkeys(METRIC_COLUMNS, math.nan)
    abs_nm = np.abs(e_nm, out=scratch("abs_nm", e.shape))
    # the 100th percentile is max |e| exactly (rank n - 1, weight 0), found among the
    # largest values the two others are selected from: no pass of its own either. abs_nm
    # is this function's scratch (it holds e^2 next), so it may be reordered
    p95, p99, max_nm = percentiles(abs_nm, (95.0, 99.0, 100.0), overwrite_input=True)
    out: dict[str, float] = {
        "max_error_nm": float(max_nm),
        "mean_error_nm": mean_nm,
        "p95_abs_error_nm": float(p95),
        "p99_abs_error_nm": float(p99),
    }
    sq_nm = np.square(e_nm, out=abs_nm)  # = e_nm**2; |e_nm| is not needed any more
    out["rmse_nm"] = float(np.sqrt(np.mean(sq_nm)))

    out.update(_spectral_summary(*error_psd(e, sample_time_s), sample_time_s))
    return {key: out[key] for key in METRIC_COLUMNS}


def _spectral_summary(freq: np.ndarray, psd: np.ndarray, sample_time_s: float) -> dict[str, float]:
    """``psd_peak_hz`` and the band RMS values of :func:`error_metrics` from a Welch PSD."""
    out: dict[str, float] = {}
    df = freq[1] - freq[0] if freq.size > 1 else 1.0 / sample_time_s
    if freq.size > 1 and np.any(psd[1:] > 0):
        out["psd_peak_hz"] = float(freq[1 + np.argmax(psd[1:])])
    else:
        out["psd_peak_hz"] = 0.0
    for name, lo, hi in BANDS_HZ:
        in_band = (freq >= lo) & (freq < hi)
        out[name] = float(np.sqrt(np.sum(psd[in_band]) * df))
    return out


#: Relative error bound of the streamed percentiles (:class:`StreamingMetrics`): each is
#: within this fraction of numpy's linear percentile of the same samples.
PERCENTILE_RELATIVE_ERROR = 1e-4

#: Smallest and largest |e| (nm) the streamed percentiles resolve: 1e-9 nm (1e-18 m) is
#: counted as 0 below, 1e12 nm (1 km, far past any position bound) is the top bin.
_SKETCH_MIN_NM = 1e-9
_SKETCH_MAX_NM = 1e12


class StreamingMetrics:
    """The metrics of :func:`error_metrics` over a window fed in consecutive chunks.

    Memory does not grow with the window's length: a long run's error is never held whole
    (``study.simulation`` feeds it chunk by chunk from the kernel).

    * ``rmse_nm`` (Eq. 35), ``max_error_nm`` (Eq. 36) and ``mean_error_nm`` are exact: sums
      of squares and of values and the largest ``|e|``, accumulated chunk by chunk (they
      differ from :func:`error_metrics` only by rounding, ~1e-15 relative).
    * ``p95_abs_error_nm``, ``p99_abs_error_nm``: from a histogram of ``|e|`` on
      logarithmic bins (the DDSketch mapping, Masson, Rim & Lee, VLDB 2019: bin ``i`` holds
      ``gamma^(i-1) < |e| <= gamma^i``, ``gamma = (1 + a) / (1 - a)``, read as
      ``2 gamma^i / (gamma + 1)``), with numpy's linear interpolation between the two order
      statistics. Each is within ``a =`` :data:`PERCENTILE_RELATIVE_ERROR` of the exact
      value, relative (|e| below 1e-9 nm counts as 0). 242 000 bins, 1.9 MB.
    * The spectrum is the same Welch PSD as :func:`error_psd` (Hann, 50 % overlap, the
      segment length of :func:`welch_nperseg` for the whole window, the global mean
      removed): each segment's spectrum ``X_s`` is summed as ``sum |X_s|^2`` and
      ``sum X_s``, computed on ``e - c`` with ``c`` the first chunk's mean; the global mean
      ``m`` is removed at the end exactly, ``sum |X_s - (m - c) W|^2 = sum |X_s|^2 -
      2 (m - c) Re(conj(W) sum X_s) + n_seg (m - c)^2 |W|^2`` with ``W`` the window's
      transform. The PSD equals :func:`error_psd`'s up to rounding.

    Parameters
    ----------
    n_samples : int
        Samples the window will hold (sets the Welch segment length, as for the whole
        record); feeding fewer or more is allowed, the segment stays.
    sample_time_s : float
        Sample time in seconds (> 0).
    """

    def __init__(self, n_samples: int, sample_time_s: float) -> None:
        if not (math.isfinite(sample_time_s) and sample_time_s > 0):
            raise ValueError(f"sample_time_s must be positive and finite, got {sample_time_s}")
        self.sample_time_s = sample_time_s
        self.fs = 1.0 / sample_time_s
        self.nperseg = welch_nperseg(max(1, int(n_samples)), self.fs)
        self.hop = self.nperseg - self.nperseg // 2
        self.count = 0
        self.finite = True
        self._sum = 0.0
        self._sumsq = 0.0
        self._max = 0.0
        a = PERCENTILE_RELATIVE_ERROR
        self._ln_gamma = math.log((1 + a) / (1 - a))
        self._key_lo = math.ceil(math.log(_SKETCH_MIN_NM) / self._ln_gamma)
        n_keys = math.ceil(math.log(_SKETCH_MAX_NM) / self._ln_gamma) - self._key_lo + 1
        self._bins = np.zeros(n_keys + 1, dtype=np.int64)  # bin 0: |e| below the range
        self._shift_m: float | None = None
        self._tail = np.zeros(0)
        self._n_seg = 0
        nf = self.nperseg // 2 + 1
        self._power = np.zeros(nf)
        self._spectrum = np.zeros(nf, dtype=complex)

    def update(self, e_m: np.ndarray) -> None:
        """Add the next samples ``e_m`` (m, 1-D) of the window."""
        e = np.asarray(e_m, dtype=float)
        if e.ndim != 1:
            raise ValueError(f"e_m must be one-dimensional, got shape {e.shape}")
        if e.size == 0:
            return
        self.count += e.size
        if not self.finite or not np.all(np.isfinite(e)):
            self.finite = False  # every metric NaN, as error_metrics
            return
        e_nm = e * M_TO_NM
        self._sum = math.fsum((self._sum, float(np.sum(e_nm))))
        self._sumsq = math.fsum((self._sumsq, float(np.dot(e_nm, e_nm))))
        abs_nm = np.abs(e_nm, out=e_nm)
        self._max = max(self._max, float(abs_nm.max()))
        self._add_to_sketch(abs_nm)
        if self._shift_m is None:
            self._shift_m = float(e.mean())
        self._add_segments(e)

    def _add_to_sketch(self, abs_nm: np.ndarray) -> None:
        small = abs_nm < _SKETCH_MIN_NM
        with np.errstate(divide="ignore"):
            keys = np.ceil(np.log(abs_nm) / self._ln_gamma)
        keys[small] = self._key_lo - 1
        idx = np.clip(keys - (self._key_lo - 1), 0, self._bins.size - 1).astype(np.intp)
        self._bins += np.bincount(idx, minlength=self._bins.size)

    def _add_segments(self, e: np.ndarray) -> None:
        _, win, _ = psd_window_and_transform(self.nperseg, self.fs)
        x = np.subtract(e, self._shift_m) * M_TO_NM
        buf = np.concatenate((self._tail, x)) if self._tail.size else x
        n_full = 0 if buf.size < self.nperseg else (buf.size - self.nperseg) // self.hop + 1
        if n_full:
            segs = np.lib.stride_tricks.sliding_window_view(buf, self.nperseg)[:: self.hop]
            rows = max(1, 4 * 16384 // self.nperseg)
            for s0 in range(0, n_full, rows):
                spec = np.fft.rfft(segs[s0 : min(n_full, s0 + rows)] * win, axis=-1)
                self._power += np.sum(spec.real**2 + spec.imag**2, axis=0)
                self._spectrum += np.sum(spec, axis=0)
            self._n_seg += n_full
        self._tail = buf[n_full * self.hop :].copy()

    def _percentile(self, q: float) -> float:
        """numpy's linear percentile ``q`` of ``|e|``, each order statistic from the sketch."""
        virtual = (self.count - 1) * (q / 100)
        lo_rank = math.floor(virtual)
        hi_rank = min(lo_rank + 1, self.count - 1)
        cum = np.cumsum(self._bins)
        values = []
        for rank in (lo_rank, hi_rank):
            b = int(np.searchsorted(cum, rank, side="right"))
            if b == 0:
                values.append(0.0)
            else:
                key = b + self._key_lo - 1
                gamma = math.exp(self._ln_gamma)
                values.append(min(self._max, 2.0 * math.exp(key * self._ln_gamma) / (gamma + 1)))
        frac = virtual - lo_rank
        return values[0] + (values[1] - values[0]) * frac

    def result(self) -> dict[str, float]:
        """The metrics in the order of :data:`METRIC_COLUMNS`; all NaN if any sample was not
        finite; raises ``ValueError`` if no sample was fed."""
        if self.count == 0:
            raise ValueError("e_m is empty: the evaluation window contains no samples")
        if not self.finite:
            return dict.fromkeys(METRIC_COLUMNS, math.nan)
        n = self.count
        mean_nm = self._sum / n
        out: dict[str, float] = {
            "rmse_nm": math.sqrt(self._sumsq / n),
            "max_error_nm": self._max,
            "mean_error_nm": mean_nm,
            "p95_abs_error_nm": self._percentile(95.0),
            "p99_abs_error_nm": self._percentile(99.0),
        }
        out.update(_spectral_summary(*self.psd(), self.sample_time_s))
        return {key: out[key] for key in METRIC_COLUMNS}

    def psd(self) -> tuple[np.ndarray, np.ndarray]:
        """``(freq_hz, psd_nm2_per_hz)``: :func:`error_psd` of the samples fed so far."""
        freq, _, w = psd_window_and_transform(self.nperseg, self.fs)
        if self._n_seg == 0:
            raise ValueError(f"fewer samples ({self.count}) than one Welch segment")
        delta = self._sum / self.count - self._shift_m * M_TO_NM  # m - c, in nm
        k = self._n_seg
        total = (
            self._power
            - 2.0 * delta * (w.conj() * self._spectrum).real
            + k * delta * delta * (w.real**2 + w.imag**2)
        )
        np.maximum(total, 0.0, out=total)  # rounding in the correction never makes it negative
        total[1 : -1 if self.nperseg % 2 == 0 else None] *= 2  # one-sided: but DC and Nyquist
        return freq.copy(), total / k
