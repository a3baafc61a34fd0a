"""Faster, bit-identical versions of the two costly steps of the error metrics.

* :func:`welch`: ``scipy.signal.welch`` (Hann, 50 % overlap, no detrend, density) with one
  batched FFT over the segments, the window built once per segment length, and the power
  and its mean over the segments computed in the FFT's layout (numpy's summation order);
* :func:`percentiles`: ``numpy.percentile`` (linear method), selecting one rank at a time
  (in place where the caller allows, else in a copy);
* :func:`scratch`: per-thread work arrays, reused from run to run (on this machine a fresh
  1 MB array costs about as much in page faults as the arithmetic done on it).

Each returns the library's result to the last bit: the same operations in the same order
on the same memory layout. ``tests/unit/analysis`` compares them with the libraries.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Sequence

import numpy as np

_LOCAL = threading.local()


def scratch(name: str, shape: tuple[int, ...]) -> np.ndarray:
    """An uninitialised float64 array of ``shape``, this thread's own, reused by ``name``.

    The caller overwrites it entirely and lets no reference escape: the next call with the
    same name hands out the same memory.
    """
    arrays = getattr(_LOCAL, "arrays", None)
    if arrays is None:
        arrays = _LOCAL.arrays = {}
    a = arrays.get(name)
    if a is None or a.shape != shape:
        a = arrays[name] = np.empty(shape)
    return a


@functools.lru_cache(maxsize=16)
def _psd_window(nperseg: int, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """``(freq_hz, window)``: the Hann window scaled to a density, and the frequencies.

    Taken from the :class:`scipy.signal.ShortTimeFFT` that :func:`scipy.signal.welch`
    builds for these arguments, so the scaling is scipy's to the last bit; read-only.
    """
    from scipy import signal  # imported on use: scipy.signal costs seconds at start-up

    sft = signal.ShortTimeFFT(
        signal.get_window("hann", nperseg),
        nperseg - nperseg // 2,
        fs,
        fft_mode="onesided",
        mfft=nperseg,
        scale_to="psd",
        phase_shift=None,
    )
    freq = sft.f
    freq.setflags(write=False)
    return freq, sft.win


@functools.lru_cache(maxsize=2)
def psd_window_and_transform(nperseg: int, fs: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(freq_hz, window, rfft(window))`` of :func:`welch`'s segments; read-only.

    The transform removes a constant from every segment's spectrum after the fact (the
    streamed PSD of :class:`npmdm_cli.analysis.metrics.StreamingMetrics`).
    """
    freq, win = _psd_window(nperseg, fs)
    w = np.fft.rfft(win)
    w.setflags(write=False)
    return freq, win, w


def welch(x: np.ndarray, fs: float, nperseg: int) -> tuple[np.ndarray, np.ndarray]:
    """``scipy.signal.welch(x, fs, "hann", nperseg, nperseg // 2, detrend=False)``.

    The operations of scipy's ``csd`` -> ``ShortTimeFFT.spectrogram`` (1.17), in the same
    order and memory layout: window each segment, real FFT, ``re^2 + im^2``, double all
    bins but DC and Nyquist, mean over the segments (frequency-major, as scipy holds it).
    One batched FFT replaces scipy's call per segment. The segments never reach past the
    record (``(n_seg - 1) * hop + nperseg <= n``), so scipy's zero padding never enters.
    """
    freq, win = _psd_window(nperseg, fs)
    hop = nperseg - nperseg // 2
    n_seg = (x.size - nperseg // 2) // hop
    nf = nperseg // 2 + 1
    segs = np.lib.stride_tricks.sliding_window_view(x, nperseg)[::hop][:n_seg]
    # scipy holds (frequency, segment); element-wise the layout changes no bit, and the
    # mean over segments is numpy's own summation order (_mean_rows), so the FFT's layout
    # (segment, frequency) is kept: no transposed (cache-unfriendly) reads of the spectrum
    psd = scratch("welch_psd", (n_seg, nf))
    # a few segments at a time, each row's transform the same: the windowed segments and
    # their spectrum stay in the core's cache (all at once they are 4 MB at 16 x 16384)
    rows = max(1, min(n_seg, WELCH_CHUNK_VALUES // nperseg))
    windowed = scratch("welch_segments", (rows, nperseg))
    im2 = scratch("welch_im2", (rows, nf))
    for s0 in range(0, n_seg, rows):
        k = min(rows, n_seg - s0)
        w = np.multiply(segs[s0 : s0 + k], win, out=windowed[:k])
        spec = _rfft_rows(w)
        p = np.square(spec.real, out=psd[s0 : s0 + k])
        p += np.square(spec.imag, out=im2[:k])
        p[:, 1 : -1 if nperseg % 2 == 0 else None] *= 2  # one-sided: but DC and Nyquist
    mean = _mean_rows(psd) if n_seg > 1 else psd[0].copy()
    return freq.copy(), mean


#: Values of the windowed segments transformed at a time by :func:`welch` (4 x 16384:
#: 0.5 MB, and as much again for their spectrum).
WELCH_CHUNK_VALUES = 4 * 16384


#: numpy's pairwise summation: blocks of at most this many values are summed with eight
#: accumulators (``PW_BLOCKSIZE`` of numpy/_core/src/umath/loops_utils.h.src).
_PW_BLOCKSIZE = 128


def _pairwise_rows(a: np.ndarray) -> np.ndarray:
    """The sum over the rows of ``a`` in the order of numpy's ``pairwise_sum``.

    What ``np.add.reduce`` does along a contiguous axis, row by row instead of element by
    element: under 8 values one after another; up to 128 eight interleaved partial sums,
    combined as ``((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))``, then the rest; above,
    the two halves (the first a multiple of 8) summed so and added.
    """
    n = a.shape[0]
    if n < 8:
        res = a[0].copy()  # numpy starts from -0.0, and -0.0 + v is v
        for i in range(1, n):
            res += a[i]
        return res
    if n <= _PW_BLOCKSIZE:
        r = a[0:8].copy()
        for i in range(8, n - n % 8, 8):
            r += a[i : i + 8]
        res = np.add(r[0], r[1])
        res += np.add(r[2], r[3], out=r[2])
        q = np.add(r[4], r[5], out=r[4])
        q += np.add(r[6], r[7], out=r[6])
        res += q
        for j in range(n - n % 8, n):
            res += a[j]
        return res
    half = n // 2
    half -= half % 8
    res = _pairwise_rows(a[:half])
    res += _pairwise_rows(a[half:])
    return res


def _mean_rows(a: np.ndarray) -> np.ndarray:
    """``a.T.mean(axis=-1)`` for a C-contiguous 2-D ``a`` (the mean over its rows) to the
    last bit, without transposing: numpy's reduction starts from ``0.0``, adds the
    pairwise sum (:func:`_pairwise_rows`) and divides by the count."""
    total = _pairwise_rows(a)
    total += 0.0  # the reduction's initial value: turns a -0.0 sum into 0.0, as numpy does
    total /= a.shape[0]
    return total


def _rfft_rows(x: np.ndarray) -> np.ndarray:
    """``scipy.fft.rfft(x, axis=-1)`` of a C-contiguous 2-D float64 ``x``, into a reused
    complex array: the pocketfft call scipy makes, with ``out`` (a fresh 2 MB result costs
    as much as the FFT here). Falls back to ``scipy.fft.rfft`` if that call is not there."""
    from scipy import fft

    out = _complex_scratch((x.shape[0], x.shape[1] // 2 + 1))
    try:
        from scipy.fft._pocketfft import pypocketfft

        return pypocketfft.r2c(x, (1,), True, 0, out, 1)
    except (ImportError, AttributeError, TypeError):  # a scipy without it: the public call
        return fft.rfft(x, axis=-1)


def _complex_scratch(shape: tuple[int, int]) -> np.ndarray:
    """This thread's complex work array: its first ``shape[0]`` rows (contiguous), kept
    while the row length stays (welch's last chunk may have fewer rows)."""
    arrays = getattr(_LOCAL, "complex", None)
    if arrays is None or arrays.shape[1] != shape[1] or arrays.shape[0] < shape[0]:
        arrays = _LOCAL.complex = np.empty(shape, dtype=complex)
    return arrays[: shape[0]]


def _linear_positions(n: int, q: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """numpy's ``method="linear"`` indexes and weights: ``(previous, next, gamma)``.

    ``virtual = (n - 1) q`` with ``q = percent / 100`` (numpy's ``_QuantileMethods``),
    clipped as its ``_get_indexes`` clips it.
    """
    quantiles = np.true_divide(np.asarray(q, dtype=float), 100)
    virtual = (n - 1) * quantiles
    previous = np.floor(virtual)
    nxt = previous + 1
    above = virtual >= n - 1
    previous[above], nxt[above] = n - 1, n - 1
    below = virtual < 0
    previous[below], nxt[below] = 0, 0
    gamma = np.asanyarray(virtual - previous, dtype=virtual.dtype)
    return previous.astype(np.intp), nxt.astype(np.intp), gamma


def percentiles(a: np.ndarray, q: Sequence[float], overwrite_input: bool = False) -> np.ndarray:
    """``numpy.percentile(a, q)`` (linear) of a finite 1-D float64 ``a``, bit for bit.

    Each order statistic it interpolates between is one value whatever finds it: they are
    selected rank after rank, each among the values above the previous one (a partition
    with several ranks at once costs ~7x one rank here). With ``overwrite_input`` ``a``
    itself is partitioned (reordered), as numpy's ``overwrite_input`` allows, which is the
    cheapest; otherwise a copy is. The interpolation is numpy's ``_lerp``.
    """
    previous, nxt, gamma = _linear_positions(a.size, q)
    top = a if overwrite_input else a.copy()
    start = 0
    for rank in np.unique(np.concatenate((previous, nxt))):
        top[start:].partition(rank - start)  # top[rank] now the rank-th smallest of top
        start = rank + 1  # what follows is >= top[rank]: the next ranks are among it
    lo, hi = top[previous], top[nxt]
    diff = hi - lo
    out = np.add(lo, diff * gamma)
    np.subtract(hi, diff * (1 - gamma), out=out, where=gamma >= 0.5)
    return out
