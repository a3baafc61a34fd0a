"""Recovery after a robustness event: the peak error and the recovery time.

The thesis judges a controller by the RMSE and the maximum error over a window (Eq. 35-36).
After a scheduled change of the plant or a sensor fault (:mod:`npmdm_cli.config.scenario`)
two more numbers say how hard the event hit and how fast the loop got back:

* ``pre_event_rmse_nm``: the RMS of ``e`` over ``[t_ev - pre_s, t_ev)`` (Eq. 35 on that
  window; clipped at the metrics window's start), ``t_ev`` the first event's time;
* ``peak_error_after_nm``: ``max |e|`` over ``[t_ev, t_end)`` (Eq. 36 on that window), ``t_end``
  the next event's time or the end of the run;
* ``recovery_band_nm``: ``band = max(factor * pre_event_rmse, floor_m)`` (defaults 3 and
  1 nm: three times the pre-event RMS, and never tighter than the 1 nm sensor noise of
  Section 4.2);
* ``recovery_time_s``: the time from ``t_ev`` until ``|e|`` stays within the band up to
  ``t_end``: ``t_last + Ts - t_ev`` with ``t_last`` the last sample outside the band (0 if
  it never leaves the band; NaN -- "not recovered" -- if the last sample before ``t_end``
  is outside).

The band is loose when the pre-event error is a large periodic tracking error (a fast
sine): then the event's own effect is better read from the run's nominal twin, the same
run (same controller, same noise samples) without the scenario, ``e_nom``:

* ``peak_excess_nm``: ``max |e - e_nom|`` over ``[t_ev, t_end)``;
* ``excess_recovery_time_s``: the time from ``t_ev`` until ``|e - e_nom|`` stays within
  ``floor_m`` up to ``t_end`` (same rule as above).

All times in s, errors in nm (the units of the thesis's tables).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "BAND_COLUMNS",
    "EXCESS_COLUMNS",
    "RECOVERY_COLUMNS",
    "excess_metrics",
    "recovery_metrics",
]

M_TO_NM = 1e9

BAND_COLUMNS: tuple[str, ...] = (
    "pre_event_rmse_nm",
    "peak_error_after_nm",
    "recovery_band_nm",
    "recovery_time_s",
)
"""Keys of :func:`recovery_metrics`."""
EXCESS_COLUMNS: tuple[str, ...] = ("peak_excess_nm", "excess_recovery_time_s")
"""Keys of :func:`excess_metrics`."""
RECOVERY_COLUMNS: tuple[str, ...] = BAND_COLUMNS + EXCESS_COLUMNS
"""runs.csv columns of scenario runs."""

RECOVERY_TITLES: dict[str, str] = {
    "peak_error_after_nm": "Peak error after the event (nm)",
    "recovery_time_s": "Recovery time (s; - = not recovered)",
    "peak_excess_nm": "Peak excess over the nominal run, max |e - e_nom| (nm)",
    "excess_recovery_time_s": "Time until |e - e_nom| stays within the floor (s)",
}
"""Report-table titles of the two headline recovery metrics."""


def recovery_metrics(
    e: np.ndarray,
    ts: float,
    t_event_s: float,
    *,
    factor: float = 3.0,
    floor_m: float = 1e-9,
    pre_s: float = 1.0,
    t_start_s: float = 0.0,
    t_end_s: float | None = None,
) -> dict[str, float]:
    """Peak error and recovery time of the error ``e`` (m, one per sample ``k Ts``).

    Parameters
    ----------
    e
        Tracking error per sample (NaN after a divergence).
    ts
        Sample time (s).
    t_event_s
        The first event's time; the event starts at sample ``ceil(t_event_s / ts)``.
    factor, floor_m
        The recovery band ``max(factor * pre-event RMS, floor_m)`` (module docstring).
    pre_s
        Length of the pre-event window (s); it starts no earlier than ``t_start_s``.
    t_end_s
        End of the post-event window (the next event), or None for the end of the run.

    Returns
    -------
    dict
        :data:`BAND_COLUMNS`; NaN where undefined (no pre-event samples, a divergence,
        or not recovered by the end of the run).
    """
    e = np.asarray(e, dtype=float)
    n = e.shape[0]
    k_ev = min(n, int(math.ceil(t_event_s / ts - 1e-9)))
    k_pre = max(0, int(math.ceil(max(t_start_s, t_event_s - pre_s) / ts - 1e-9)))
    k_end = n if t_end_s is None else min(n, int(math.ceil(t_end_s / ts - 1e-9)))
    pre, post = e[k_pre:k_ev], e[k_ev:k_end]
    nan = float("nan")
    out = dict.fromkeys(BAND_COLUMNS, nan)
    if pre.size:
        out["pre_event_rmse_nm"] = float(np.sqrt(np.mean(pre**2))) * M_TO_NM
    if not post.size or not np.all(np.isfinite(post)):
        return out  # a divergence: no peak, no recovery
    abs_post = np.abs(post)
    out["peak_error_after_nm"] = float(abs_post.max()) * M_TO_NM
    pre_rms = out["pre_event_rmse_nm"] / M_TO_NM if pre.size else 0.0
    band = max(factor * pre_rms, floor_m)
    out["recovery_band_nm"] = band * M_TO_NM
    out["recovery_time_s"] = settle_time(abs_post, band, ts)
    return out


def settle_time(abs_post: np.ndarray, band: float, ts: float) -> float:
    """Time from the first sample until ``abs_post`` stays within ``band`` (NaN: never)."""
    outside = np.flatnonzero(abs_post > band)
    if not outside.size:
        return 0.0
    if outside[-1] < abs_post.size - 1:
        return float(outside[-1] + 1) * ts
    return float("nan")


def excess_metrics(
    e: np.ndarray,
    e_nominal: np.ndarray,
    ts: float,
    t_event_s: float,
    *,
    floor_m: float = 1e-9,
    t_end_s: float | None = None,
) -> dict[str, float]:
    """Peak of ``|e - e_nom|`` after the event and the time until it stays within ``floor_m``.

    ``e_nominal`` is the same run without the scenario (same noise samples), so before the
    event the difference is exactly 0. Returns :data:`EXCESS_COLUMNS` (NaN on a divergence).
    """
    d = np.asarray(e, dtype=float) - np.asarray(e_nominal, dtype=float)
    n = d.shape[0]
    k_ev = min(n, int(math.ceil(t_event_s / ts - 1e-9)))
    k_end = n if t_end_s is None else min(n, int(math.ceil(t_end_s / ts - 1e-9)))
    post = np.abs(d[k_ev:k_end])
    if not post.size or not np.all(np.isfinite(post)):
        return dict.fromkeys(EXCESS_COLUMNS, float("nan"))
    return {
        "peak_excess_nm": float(post.max()) * M_TO_NM,
        "excess_recovery_time_s": settle_time(post, floor_m, ts),
    }
