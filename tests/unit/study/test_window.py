"""The metrics window ``[t0, t1)`` of ``metrics.window_s`` in samples, counted by hand."""

from __future__ import annotations

import pytest

from npmdm_cli.study.packing import window_slice

TS = 1e-4


@pytest.mark.parametrize(
    "window,want",
    [
        ((0.0, None), (0, 1000)),  # the whole run
        ((0.01, None), (100, 1000)),  # the first 10 ms left out
        ((0.01, 0.05), (100, 500)),
        ((0.00995, 0.05), (100, 500)),  # 99.5 samples: the first sample at or after t0
        ((0.2, None), (1000, 1000)),  # after the end: empty
        ((0.0, 0.5), (0, 1000)),  # an end after the run is the run's end
    ],
)
def test_window_slice_counts_samples(window, want):
    sl = window_slice(1000, TS, window)
    assert (sl.start, sl.stop) == want
