"""Constant-velocity windows of a log and their steady-state friction force (Eq. 1).

At constant velocity ``z_ddot = 0`` and Eq. (1), ``m z_ddot = k_m k_r u - c z - d z_dot -
F_r(z_dot)``, leaves ``F_r(v) + d v = k_m k_r u - c z``. Averaged over a window of steady
motion, the right-hand side is one point of the friction curve of Eq. (3).

Windows are found from the reference ``r`` when the log has one (its cruise is exact),
otherwise from a Savitzky-Golay velocity of the measured position ``y``. Each window is
trimmed at both ends and loses a settling time at its start (the closed loop settles
after each ramp), its velocity is the slope
of a straight-line fit of ``y``, and it is rejected when the motion in it is not steady:
below about 0.1 mm/s the Table-10 friction's negative slope (about
``(F_s - F_c) delta / v``) exceeds the loop's damping and the stage sticks and slips.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.signal import savgol_filter

__all__ = ["SEGMENT_COLUMNS", "SegmentOptions", "SteadyForces", "steady_forces"]

SEGMENT_COLUMNS = (
    "t_start_s",
    "t_end_s",
    "samples",
    "velocity_m_s",
    "position_m",
    "force_N",
    "force_std_N",
    "ripple",
    "used",
    "reason",
)
"""Columns of :attr:`SteadyForces.segments`, one row per constant-velocity window."""


@dataclass(frozen=True)
class SegmentOptions:
    """How windows are found and judged.

    Attributes
    ----------
    trim : float
        Fraction of each cruise left out at each end, 0 <= trim < 0.5.
    settle_s : float
        Time [s] left out at the start of each cruise, besides ``trim``: the closed loop
        settles after the ramp (PI-SFC poles near -100 rad/s: e^-10 after 0.1 s). A
        transient in the window biases the fitted stiffness and the high-speed forces.
    min_duration_s : float
        Shortest trimmed window [s]; shorter plateaus (the fragments of stick-slip motion
        when windows are searched on ``y``) are rejected.
    v_floor_m_s : float
        Speeds below this count as rest when windows are searched.
    plateau_tol : float
        A sample belongs to a cruise when its speed is within this fraction of the move's
        top speed.
    ripple_max : float
        Largest ``std(v) / |v|`` of the measured velocity in a window for steady motion
        (steady windows of the 1 nm simulation: <= 0.03 %; stick-slip: >= 2 %).
    smooth_s : float
        Savitzky-Golay window [s] of the velocity estimate from ``y``.
    hold_samples : float
        Samples from the instant ``y`` is read to the middle of the interval over which
        ``u`` acts: 0.5 for the zero-order hold (add the actuator delay, if any). The
        spring force during the hold is ``c (y + v hold_samples Ts)``; leaving the shift
        out biases the viscous term by ``c Ts / 2`` (0.0175 N s/m for Table 10).
    """

    trim: float = 0.2
    settle_s: float = 0.1
    min_duration_s: float = 0.05
    v_floor_m_s: float = 1.0e-6
    plateau_tol: float = 0.02
    ripple_max: float = 0.01
    smooth_s: float = 0.02
    hold_samples: float = 0.5


@dataclass(frozen=True)
class SteadyForces:
    """Steady-state friction forces of a log's windows.

    Attributes
    ----------
    segments : pandas.DataFrame
        One row per window, columns :data:`SEGMENT_COLUMNS`; ``force_N`` is
        ``mean(k_m k_r u - c y) - d v``, i.e. ``F_r(v)`` plus any constant offset.
    stiffness_N_per_m : float
        The ``c`` subtracted: given, or fitted from the windows (``stiffness_fitted``).
    stiffness_fitted : bool
        True if ``c`` was estimated from the data.
    """

    segments: pd.DataFrame
    stiffness_N_per_m: float
    stiffness_fitted: bool

    @property
    def used(self) -> pd.DataFrame:
        """The rows that enter the fit."""
        return self.segments[self.segments["used"]]


def _velocity(y: np.ndarray, ts: float, smooth_s: float) -> np.ndarray:
    """Savitzky-Golay (quadratic) derivative of ``y`` over about ``smooth_s``."""
    n = len(y)
    width = max(5, int(round(smooth_s / ts)) | 1)
    if width > n:
        width = n if n % 2 else n - 1
    if width < 3:
        return np.gradient(y, ts)
    return savgol_filter(y, width, min(2, width - 1), deriv=1, delta=ts)


def _cruises(v: np.ndarray, opt: SegmentOptions) -> list[tuple[int, int]]:
    """``[start, stop)`` index ranges where ``v`` is on the plateau of one move."""
    moving = np.abs(v) > opt.v_floor_m_s
    sign = np.sign(v) * moving
    edges = np.flatnonzero(np.diff(sign) != 0) + 1
    bounds = np.concatenate([[0], edges, [len(v)]])
    out = []
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if sign[a] == 0 or b - a < 3:
            continue
        speed = np.abs(v[a:b])
        top = np.percentile(speed, 90.0)
        on = np.flatnonzero(speed >= (1.0 - opt.plateau_tol) * top)
        if on.size:
            out.append((a + int(on[0]), a + int(on[-1]) + 1))
    return out


def _fit_stiffness(windows: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """Within-window least squares of ``f = c y + b_k``: one slope, one offset per window."""
    num = sum(float(np.dot(y - y.mean(), f - f.mean())) for y, f in windows)
    den = sum(float(np.dot(y - y.mean(), y - y.mean())) for y, _ in windows)
    if not den > 0.0:
        raise ValueError("the windows do not move: stiffness cannot be fitted (give --stiffness)")
    return num / den


def _windows(
    t: np.ndarray,
    y: np.ndarray,
    force: np.ndarray,
    v_y: np.ndarray,
    v_ref: np.ndarray,
    ts: float,
    opt: SegmentOptions,
) -> tuple[list[dict], list[tuple[np.ndarray, np.ndarray] | None]]:
    """The trimmed cruise windows: a row each (used, or the reason not) and ``(y, F)``.

    ``force`` is the actuator force ``k_m k_r u`` of Eq. (1) per sample; a window is
    ``None`` when too short, and unused when its velocity ripple exceeds ``ripple_max``.
    """
    rows: list[dict] = []
    windows: list[tuple[np.ndarray, np.ndarray] | None] = []
    for a, b in _cruises(v_ref, opt):
        k = int(opt.trim * (b - a))
        # the settle time in samples can exceed the cruise (a tiny time step): too short
        a2, b2 = min(a + k + int(round(opt.settle_s / ts)), b - k), b - k
        row = {"t_start_s": float(t[a2 if a2 < b2 else a]), "t_end_s": float(t[b2 - 1]),
               "samples": b2 - a2}  # fmt: skip
        if b2 - a2 < max(3, round(opt.min_duration_s / ts)):
            rows.append({**row, "used": False, "reason": "too short"})
            windows.append(None)
            continue
        tt, yy = t[a2:b2], y[a2:b2]
        slope = float(np.polyfit(tt - tt[0], yy, 1)[0])
        ripple = float(np.std(v_y[a2:b2]) / abs(slope)) if slope else np.inf
        steady = ripple <= opt.ripple_max
        reason = "" if steady else f"not steady (velocity ripple {ripple:.0%}: stick-slip?)"
        rows.append({**row, "velocity_m_s": slope, "ripple": ripple, "used": steady,
                     "reason": reason})  # fmt: skip
        windows.append((yy, force[a2:b2]))
    return rows, windows


def _window_forces(
    rows: list[dict], windows: list[tuple[np.ndarray, np.ndarray] | None], c: float, shift: float
) -> None:
    """Add ``position_m``, ``force_N`` and ``force_std_N`` to each window's row, in place.

    ``force_N = mean(k_m k_r u - c y) - shift v`` (Eq. 1 with ``m z_ddot ~ 0``), ``shift``
    being ``c h Ts + d``.
    """
    for row, w in zip(rows, windows, strict=True):
        if w is None:
            continue
        yy, ff = w
        row["position_m"] = float(yy.mean())
        force = ff - c * yy
        row["force_N"] = float(force.mean() - shift * row["velocity_m_s"])
        row["force_std_N"] = float(force.std())


def steady_forces(
    t: np.ndarray,
    y: np.ndarray,
    u: np.ndarray,
    *,
    force_gain_N: float,
    stiffness_N_per_m: float | None = None,
    damping_N_s_per_m: float = 0.0,
    r: np.ndarray | None = None,
    options: SegmentOptions | None = None,
) -> SteadyForces:
    """Find the constant-velocity windows of a log and their steady friction forces.

    Parameters
    ----------
    t : numpy.ndarray
        Uniform sample times [s].
    y : numpy.ndarray
        Measured position [m].
    u : numpy.ndarray
        Control output (unitless; the force is ``force_gain_N * u``).
    force_gain_N : float
        ``k_m k_r`` of Eq. (1) [N per unit u].
    stiffness_N_per_m : float or None, optional
        Spring constant ``c``; None (default) fits it from the windows.
    damping_N_s_per_m : float, optional
        Known damping ``d`` of Eq. (1), subtracted as ``d v``; 0 leaves it in the viscous
        term of the fit (which then identifies ``sigma + d``).
    r : numpy.ndarray or None, optional
        Reference position [m]; when given, the windows are its cruises.
    options : SegmentOptions, optional
        Detection settings.

    Returns
    -------
    SteadyForces
        The windows (used and rejected, with the reason) and the stiffness subtracted.

    Raises
    ------
    ValueError
        If the log has no constant-velocity window, or the stiffness cannot be fitted.

    Notes
    -----
    ``force_N = mean(k_m k_r u - c y) - (c h Ts + d) v`` per window, from Eq. (1) with
    ``m z_ddot ~ 0`` and the hold shift ``h`` (:class:`SegmentOptions`). With both directions in the log, a constant force (a
    weight-compensation error) shows as an offset that :func:`fit_stribeck` fits apart.
    """
    opt = options or SegmentOptions()
    ts = float(np.median(np.diff(t)))
    v_y = _velocity(y, ts, opt.smooth_s)
    v_ref = np.gradient(r, ts) if r is not None else v_y
    rows, windows = _windows(t, y, force_gain_N * u, v_y, v_ref, ts, opt)
    if not rows:
        raise ValueError("no constant-velocity segment found (is this an identification log?)")
    good = [w for w, row in zip(windows, rows, strict=True) if row["used"]]
    if not good:
        reason = next((row["reason"] for row in rows if row["reason"]), "")
        raise ValueError(f"none of the {len(rows)} windows is steady (first: {reason})")
    fitted = stiffness_N_per_m is None
    c = _fit_stiffness(good) if fitted else float(stiffness_N_per_m)
    shift = c * opt.hold_samples * ts + damping_N_s_per_m  # ZOH lag, then d v (Eq. 1)
    _window_forces(rows, windows, c, shift)
    frame = pd.DataFrame(rows).reindex(columns=list(SEGMENT_COLUMNS))
    frame["used"] = frame["used"].astype(bool)
    frame["reason"] = frame["reason"].fillna("")
    return SteadyForces(frame, c, fitted)
