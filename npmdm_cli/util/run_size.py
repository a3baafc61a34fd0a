"""How much memory one run takes, and when it streams: the engine's arrays, counted.

The configuration refuses a run past :data:`npmdm_cli.config.limits.RUN_MEMORY_BUDGET_BYTES`
by :func:`run_memory_bytes`; the study streams long runs (:data:`STREAM_ABOVE_SAMPLES`,
:data:`CHUNK_SAMPLES`, ``study.simulation``) and checks kept traces by
:func:`trace_memory_bytes`. The counts were measured (``benchmarks/long_run.py``).
"""

from __future__ import annotations

#: Runs of more samples than this (419 s at 10 kHz) without a scenario are streamed: signals,
#: kernel and metrics :data:`CHUNK_SAMPLES` at a time (``study.simulation``), in memory that
#: does not grow with the duration. Every shipped run is shorter.
STREAM_ABOVE_SAMPLES = 1 << 22
#: Samples per chunk of a streamed run (105 s at 10 kHz).
CHUNK_SAMPLES = 1 << 20
#: Float64 arrays of one sample each that a whole-record run holds at its peak: r, r_dot,
#: r_ddot, noise and the sine's sin and cos (memoised), e, the metrics' three work arrays
#: and the Welch spectra; measured (``benchmarks/long_run.py``), not counted by hand.
ARRAYS_PER_SAMPLE = 12
#: The same for a streamed run's chunk: its signals, the reference's temporaries, e and the
#: streamed metrics' work arrays and spectra (``benchmarks/long_run.py``).
ARRAYS_PER_CHUNK_SAMPLE = 18
#: Trace columns kept per saved sample beside the 2 x n_features weight and feature
#: columns; at least ``engine.loop.N_TRACE`` (a test holds them together).
TRACE_COLUMNS = 18


def run_memory_bytes(duration_s: float, sample_time_s: float, streamed: bool = True) -> float:
    """Memory one run needs without traces, beyond the loaded interpreter and kernel.

    ``8 * ARRAYS_PER_SAMPLE * n`` bytes for ``n = duration_s / sample_time_s`` samples
    held whole (300 s at 10 kHz: 275 MiB), ``8 * ARRAYS_PER_CHUNK_SAMPLE * CHUNK_SAMPLES``
    (144 MiB) for a streamed run (``n > STREAM_ABOVE_SAMPLES`` and ``streamed``: no
    scenario). Within 1.5x of the measured peak (``benchmarks/long_run.py``).
    """
    n = duration_s / sample_time_s
    if n > STREAM_ABOVE_SAMPLES and streamed:
        return 8.0 * ARRAYS_PER_CHUNK_SAMPLE * CHUNK_SAMPLES
    return 8.0 * ARRAYS_PER_SAMPLE * n


def trace_memory_bytes(
    duration_s: float, sample_time_s: float, n_features: int, trace_every: int
) -> float:
    """Memory of a run's kept traces: ``8 * ceil(n / every) * (TRACE_COLUMNS + 2 n_features)``."""
    n = duration_s / sample_time_s
    kept = -(-n // trace_every)
    return 8.0 * kept * (TRACE_COLUMNS + 2 * n_features)
