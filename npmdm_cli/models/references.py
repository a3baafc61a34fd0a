"""Reference trajectories r(t) with analytic derivatives for the NPMDM vertical axis.

Every generator returns ``(r, rd, rdd)``: position [m], velocity [m/s] and acceleration
[m/s^2] in closed form. The derivatives feed the reference vector
:math:`\\tilde{\\mathbf{Y}}(t) = [r, \\dot r, \\ddot r]^T` of the feed-forward controller
(thesis Section 1.4.5, Equations (25)-(27)) and :math:`\\tilde{\\mathbf{y}} = [r, \\dot r]^T`
of the PI-SFC with feed-forward, Equation (28). The thesis obtains them on the machine
with the second-order differentiating filter of Section 1.4.3; in simulation they are
exact.

* :func:`sine` - the sine references of Section 5.1.
* :func:`constant` - a set point.
* :func:`multi_step`, :func:`double_step` - the step references of Section 5.2.
* :func:`velocity_segments` - constant-velocity runs in both directions over a log-spaced
  velocity range, the friction-identification experiment the outlook asks for (Chapter 6).

Section 5.2 ("Step reference tests") describes the steps as having "a smooth behaviour
between the stationary points", with a transition time set by a maximum velocity. With
v_max = 1 mm/s it reports that a 10 um double step peaks below 0.05 mm/s (Figure 79), a
1 mm double step below 0.75 mm/s (Figure 80), and that in the multi-step test a 3 mm step
reaches 1 mm/s and cruises from about 10 s to 11.5 s (Figure 81). Figures 53-54 sweep the
maximum velocity from 1 to 5 mm/s for a fixed 10 mm step, and all of these velocities are
reached. The thesis does not state the acceleration or jerk of its generator; the defaults
below are chosen to reproduce those statements (see the comments on
:data:`DEFAULT_A_MAX_M_S2` and :data:`DEFAULT_J_MAX_M_S3`).

Here a step is a time-optimal rest-to-rest move bounded by v_max, a_max and, optionally,
jerk j_max: a seven-segment S-curve (jerk-limited) or a three-segment trapezoid
(acceleration-limited, ``j_max=None``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

__all__ = [
    "DEFAULT_A_MAX_M_S2",
    "DEFAULT_J_MAX_M_S3",
    "DEFAULT_V_MAX_M_S",
    "constant",
    "double_step",
    "move_duration",
    "multi_step",
    "multi_step_duration",
    "scaled_limits",
    "sine",
    "velocity_levels",
    "velocity_segments",
    "velocity_segments_duration",
]

Profile = tuple[np.ndarray, np.ndarray, np.ndarray]

#: Maximum velocity of the Section 5.2 step tests (1 mm/s).
DEFAULT_V_MAX_M_S = 1.0e-3

# Default limits, chosen to match Section 5.2 with v_max = 1 mm/s. The thesis gives no
# acceleration or jerk.
#
# * An acceleration-limited trapezoid cannot match all three peak-velocity statements. A
#   short move peaks at sqrt(d * a), so "10 um peaks below 0.05 mm/s" needs
#   a < (5e-5)^2 / 1e-5 = 2.5e-4 m/s^2. "A 3 mm step reaches 1 mm/s" needs
#   v^2 / a <= 3 mm, i.e. a >= 3.3e-4 m/s^2. So the default profile is jerk-limited.
# * A move too short to reach a_max peaks at j^(1/3) * (d/2)^(2/3).
#   With j = 1.5e-3 m/s^3 the 10 um step peaks at 0.033 mm/s (< 0.05 mm/s).
# * With a = 1e-3 m/s^2 the 1 mm step reaches a_max (a^2/j = 0.67 mm/s), and its peak v
#   solves d = v (v/a + a/j), which gives 0.72 mm/s (< 0.75 mm/s). With a pure jerk limit
#   the 1 mm step would only stay below 0.75 mm/s for j < 1.7e-3 m/s^3.
# * Speeding up to 1 mm/s and braking again takes v (v/a + a/j) = 1.67 mm of travel. A
#   3 mm step therefore cruises at 1 mm/s for 1.33 s; the thesis reports about 1.5 s
#   (10 s to 11.5 s in Figure 81).
#: Default acceleration limit [m/s^2] (1 mm/s^2); see the comment above.
DEFAULT_A_MAX_M_S2 = 1.0e-3
#: Default jerk limit [m/s^3] (1.5 mm/s^3); see the comment above.
DEFAULT_J_MAX_M_S3 = 1.5e-3


class _Move(NamedTuple):
    """Segment times of one rest-to-rest move (all durations >= 0)."""

    t_j: float  # duration of each of the four jerk ramps (0 for a trapezoid)
    t_a: float  # duration of each of the two constant-acceleration segments
    t_v: float  # duration of the cruise segment
    a_peak: float  # acceleration reached [m/s^2]
    v_peak: float  # velocity reached [m/s]

    @property
    def duration(self) -> float:
        return 4.0 * self.t_j + 2.0 * self.t_a + self.t_v


def _check_limits(v_max: float, a_max: float, j_max: float | None) -> None:
    for name, value in (("v_max_m_s", v_max), ("a_max_m_s2", a_max), ("j_max_m_s3", j_max)):
        if value is None:
            continue
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


def _move_segments(distance: float, v_max: float, a_max: float, j_max: float | None) -> _Move:
    """Segment times of a time-optimal rest-to-rest move over ``|distance|``.

    One helper serves both profiles: ``j_max=None`` is treated as an infinite jerk, so the
    jerk ramps last zero time and the S-curve reduces to the trapezoid.
    """
    d = abs(float(distance))
    if d == 0.0:
        return _Move(0.0, 0.0, 0.0, 0.0, 0.0)
    j = math.inf if j_max is None else float(j_max)
    v, a = float(v_max), float(a_max)

    def ramp(v_top: float) -> tuple[float, float]:
        # Ramp and constant-acceleration times to go from rest to v_top (and back).
        if v_top * j >= a * a:  # a_max is reached
            return a / j, max(v_top / a - a / j, 0.0)
        return math.sqrt(v_top / j), 0.0

    t_j, t_a = ramp(v)
    d_ramps = v * (2.0 * t_j + t_a)  # travel while accelerating to v and braking again
    if d >= d_ramps:  # v_max is reached: cruise for the remaining distance
        v_peak, t_v = v, (d - d_ramps) / v
    else:  # too short: no cruise, and the peak velocity solves d = v (v/a + a/j)
        t_v = 0.0
        v_peak = 0.5 * a * (math.sqrt((a / j) ** 2 + 4.0 * d / a) - a / j)
        if v_peak * j >= a * a:
            t_j, t_a = ramp(v_peak)
        else:  # too short to reach a_max either: d = 2 j t_j^3
            t_j, t_a = math.cbrt(d / (2.0 * j)), 0.0
            v_peak = j * t_j * t_j
    a_peak = v_peak / (t_j + t_a)  # velocity gained = area under the acceleration
    return _Move(t_j, t_a, t_v, a_peak, v_peak)


def _write_move(t: np.ndarray, t0: float, p0: float, p1: float, move: _Move, out: Profile) -> None:
    """Write one move starting at ``t0`` from ``p0`` to ``p1`` into ``out``, then hold."""
    r, rd, rdd = out
    after = t >= t0
    r[after], rd[after], rdd[after] = p1, 0.0, 0.0
    if move.duration == 0.0:
        return
    s = math.copysign(1.0, p1 - p0)
    ap = move.a_peak
    jerk = ap / move.t_j if move.t_j > 0.0 else 0.0
    durations = (move.t_j, move.t_a, move.t_j, move.t_v, move.t_j, move.t_a, move.t_j)
    jerks = (jerk, 0.0, -jerk, 0.0, -jerk, 0.0, jerk)
    accels = (0.0, ap, ap, 0.0, 0.0, -ap, -ap)  # acceleration at each segment start
    t_end = t0 + move.duration  # the hold starts here, whatever the rounding of t_seg
    t_seg, p, v = t0, 0.0, 0.0  # time, position and velocity at the segment start
    for dur, jk, acc in zip(durations, jerks, accels, strict=True):
        if dur == 0.0:
            continue
        inside = (t >= t_seg) & (t < min(t_seg + dur, t_end))
        tau = t[inside] - t_seg
        r[inside] = p0 + s * (p + tau * (v + tau * (acc / 2.0 + tau * jk / 6.0)))
        rd[inside] = s * (v + tau * (acc + tau * jk / 2.0))
        rdd[inside] = s * (acc + tau * jk)
        p += dur * (v + dur * (acc / 2.0 + dur * jk / 6.0))
        v += dur * (acc + dur * jk / 2.0)
        t_seg += dur


def _schedule(
    waypoints_m: Sequence[float] | np.ndarray,
    dwell_s: float | Sequence[float],
    v_max_m_s: float,
    a_max_m_s2: float,
    j_max_m_s3: float | None,
    start_s: float,
    initial_m: float,
) -> tuple[list[tuple[float, float, float, _Move]], float]:
    """Validate a multi-step and return its moves ``(t0, p0, p1, move)`` and end time."""
    _check_limits(v_max_m_s, a_max_m_s2, j_max_m_s3)
    points = np.asarray(waypoints_m, dtype=float).reshape(-1)
    if points.size == 0:
        raise ValueError("waypoints_m must contain at least one position")
    dwells = np.asarray(dwell_s, dtype=float)
    if dwells.ndim > 0 and dwells.size != points.size:
        raise ValueError(f"dwell_s has {dwells.size} entries but there are {points.size} waypoints")
    dwells = np.broadcast_to(dwells.reshape(-1) if dwells.ndim else dwells, points.shape)
    if not np.all(np.isfinite(dwells)) or np.any(dwells < 0.0):
        raise ValueError(f"dwell_s must be finite and >= 0, got {dwell_s!r}")
    if not (np.all(np.isfinite(points)) and math.isfinite(start_s) and math.isfinite(initial_m)):
        raise ValueError("waypoints_m, start_s and initial_m must be finite")
    moves, t0, p0 = [], float(start_s), float(initial_m)
    for p1, dwell in zip(points.tolist(), dwells.tolist(), strict=True):
        move = _move_segments(p1 - p0, v_max_m_s, a_max_m_s2, j_max_m_s3)
        moves.append((t0, p0, p1, move))
        t0, p0 = t0 + move.duration + dwell, p1
    return moves, t0


def sine(
    t: np.ndarray,
    amplitude_m: float,
    frequency_hz: float,
    phase_rad: float = 0.0,
    offset_m: float = 0.0,
) -> Profile:
    """Sine reference ``r = offset + A sin(2 pi f t + phase)`` and its derivatives.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    amplitude_m : float
        Amplitude A [m].
    frequency_hz : float
        Frequency f [Hz].
    phase_rad : float, optional
        Phase [rad], default 0.
    offset_m : float, optional
        Constant offset [m], default 0.

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Notes
    -----
    The references of the sine tests in thesis Section 5.1 (e.g. 1 mm amplitude at
    0.25-2 Hz). ``rd = A w cos(w t + phase)`` and ``rdd = -A w^2 sin(w t + phase)`` with
    ``w = 2 pi f``.
    """
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi * frequency_hz
    arg = w * t + phase_rad
    sin, cos = np.sin(arg), np.cos(arg)
    return offset_m + amplitude_m * sin, amplitude_m * w * cos, -amplitude_m * w * w * sin


def constant(t: np.ndarray, value_m: float) -> Profile:
    """Constant reference ``r = value`` with zero derivatives.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    value_m : float
        Set point [m].

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Notes
    -----
    Useful for regulation runs and as the hold segment of the step references.
    """
    t = np.asarray(t, dtype=float)
    return np.full(t.shape, float(value_m)), np.zeros(t.shape), np.zeros(t.shape)


def move_duration(
    distance_m: float, v_max_m_s: float, a_max_m_s2: float, j_max_m_s3: float | None = None
) -> float:
    """Duration [s] of one time-optimal rest-to-rest move.

    Parameters
    ----------
    distance_m : float
        Signed travel [m]; only its magnitude matters.
    v_max_m_s, a_max_m_s2 : float
        Velocity [m/s] and acceleration [m/s^2] limits, > 0.
    j_max_m_s3 : float or None, optional
        Jerk limit [m/s^3], > 0, or None for the acceleration-limited trapezoid.

    Returns
    -------
    float
        Move duration [s]; 0 for a zero distance.

    Raises
    ------
    ValueError
        If a limit is not a finite number > 0, or the distance is not finite.

    Notes
    -----
    For long moves this is ``d/v + v/a + a/j`` (``d/v + v/a`` for the trapezoid).
    """
    _check_limits(v_max_m_s, a_max_m_s2, j_max_m_s3)
    if not math.isfinite(distance_m):
        raise ValueError(f"distance_m must be finite, got {distance_m!r}")
    return _move_segments(distance_m, v_max_m_s, a_max_m_s2, j_max_m_s3).duration


def multi_step_duration(
    waypoints_m: Sequence[float] | np.ndarray,
    dwell_s: float | Sequence[float],
    v_max_m_s: float,
    a_max_m_s2: float,
    j_max_m_s3: float | None = None,
    start_s: float = 0.0,
    initial_m: float = 0.0,
) -> float:
    """Time [s] at which the last move of a :func:`multi_step` ends plus its dwell.

    Parameters
    ----------
    waypoints_m, dwell_s, v_max_m_s, a_max_m_s2, j_max_m_s3, start_s, initial_m
        As for :func:`multi_step`.

    Returns
    -------
    float
        Absolute end time [s] (it includes ``start_s``).

    Raises
    ------
    ValueError
        As for :func:`multi_step`.

    Notes
    -----
    Equal to ``start_s + sum(move_duration(...) + dwell)`` over the moves, so a
    configuration can choose a run length that holds the final value long enough.
    """
    return _schedule(waypoints_m, dwell_s, v_max_m_s, a_max_m_s2, j_max_m_s3, start_s, initial_m)[1]


def multi_step(
    t: np.ndarray,
    waypoints_m: Sequence[float] | np.ndarray,
    dwell_s: float | Sequence[float],
    v_max_m_s: float,
    a_max_m_s2: float,
    j_max_m_s3: float | None = None,
    start_s: float = 0.0,
    initial_m: float = 0.0,
) -> Profile:
    """Smooth multi-step reference: a sequence of rest-to-rest moves with dwells.

    The reference is held at ``initial_m`` until ``start_s``. It then moves to
    ``waypoints_m[0]``, dwells, moves to ``waypoints_m[1]``, dwells, and so on, and holds
    the last waypoint to the end of ``t``.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    waypoints_m : sequence of float
        Positions to visit [m]; at least one.
    dwell_s : float or sequence of float
        Hold time after each move [s], >= 0: one value for all, or one per waypoint.
    v_max_m_s : float
        Velocity limit [m/s], > 0.
    a_max_m_s2 : float
        Acceleration limit [m/s^2], > 0.
    j_max_m_s3 : float or None, optional
        Jerk limit [m/s^3], > 0, or None (default) for the acceleration-limited trapezoid.
    start_s : float, optional
        Start time of the first move [s], default 0.
    initial_m : float, optional
        Position before the first move [m], default 0.

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Raises
    ------
    ValueError
        If a limit is not a finite number > 0, a dwell is negative, ``dwell_s`` and
        ``waypoints_m`` differ in length, or ``waypoints_m`` is empty.

    Notes
    -----
    Each move is time-optimal under the limits. With ``j_max_m_s3`` it is the
    seven-segment S-curve (jerk +j, 0, -j, 0, -j, 0, +j). When the move is too short
    to reach v_max, the cruise segment is dropped; when it is too short to reach a_max,
    the constant-acceleration segments are dropped too. Position, velocity and
    acceleration are continuous. Without a jerk limit it is the trapezoid (acceleration
    +a, 0, -a), or a triangle for short moves, whose peak velocity is
    ``sqrt(|d| a_max)``; the acceleration then jumps between segments. All values are
    evaluated in closed form. Once a move ends, the reference equals the waypoint exactly.

    Thesis Section 5.2 only says that the steps are smooth and that a maximum velocity
    sets their transition time. With v_max = 1 mm/s, a 10 um step peaks below 0.05 mm/s,
    a 1 mm step below 0.75 mm/s, and a 3 mm step reaches 1 mm/s (Figures 79-81).
    :data:`DEFAULT_A_MAX_M_S2` and :data:`DEFAULT_J_MAX_M_S3` reproduce all three. For
    the 1-5 mm/s sweep of a 10 mm step (Figures 53-54), use :func:`scaled_limits`.
    """
    t = np.asarray(t, dtype=float)
    moves, _ = _schedule(
        waypoints_m, dwell_s, v_max_m_s, a_max_m_s2, j_max_m_s3, start_s, initial_m
    )
    out = (np.full(t.shape, float(initial_m)), np.zeros(t.shape), np.zeros(t.shape))
    for t0, p0, p1, move in moves:
        _write_move(t, t0, p0, p1, move, out)
    return out


def double_step(
    t: np.ndarray,
    height_m: float,
    dwell_s: float | Sequence[float],
    v_max_m_s: float,
    a_max_m_s2: float,
    j_max_m_s3: float | None = None,
    start_s: float = 0.0,
) -> Profile:
    """The thesis's "double step": 0 -> ``height_m`` -> 0, each move followed by a dwell.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    height_m : float
        Step height [m] (10 um and 1 mm in Section 5.2).
    dwell_s : float or sequence of two floats
        Hold time after the up move and after the down move [s], >= 0.
    v_max_m_s, a_max_m_s2, j_max_m_s3, start_s
        As for :func:`multi_step`.

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Raises
    ------
    ValueError
        As for :func:`multi_step`.

    Notes
    -----
    Equivalent to ``multi_step(t, [height_m, 0.0], dwell_s, ..., initial_m=0.0)``.
    Like the thesis's double steps, it starts from the absolute zero position.
    """
    return multi_step(t, [height_m, 0.0], dwell_s, v_max_m_s, a_max_m_s2, j_max_m_s3, start_s, 0.0)


def scaled_limits(
    v_max_m_s: float,
    v_ref_m_s: float = DEFAULT_V_MAX_M_S,
    a_ref_m_s2: float = DEFAULT_A_MAX_M_S2,
    j_ref_m_s3: float | None = DEFAULT_J_MAX_M_S3,
) -> tuple[float, float | None]:
    """Acceleration and jerk limits for a step sped up to ``v_max_m_s``.

    Parameters
    ----------
    v_max_m_s : float
        Desired velocity limit [m/s], > 0.
    v_ref_m_s, a_ref_m_s2, j_ref_m_s3 : float, optional
        Reference limits to scale. The defaults are the Section 5.2 limits.

    Returns
    -------
    a_max_m_s2, j_max_m_s3 : float
        ``a_ref k^2`` and ``j_ref k^3`` with ``k = v_max / v_ref``; the jerk is None if
        ``j_ref_m_s3`` is None.

    Raises
    ------
    ValueError
        If a limit is not a finite number > 0.

    Notes
    -----
    Figures 53-54 shorten the transition time of a 10 mm step until the reached
    velocity is 1-5 mm/s, and "all the maximum velocities can be achieved by a step
    height of 10 mm". With the fixed default limits a 10 mm move peaks at about 2.8 mm/s. Scaling
    a by ``k^2`` and j by ``k^3`` time-compresses the profile by ``k`` instead, so the
    distance needed to reach v_max stays what it is at ``v_ref``: 1.67 mm with the
    defaults.
    """
    _check_limits(v_max_m_s, a_ref_m_s2, j_ref_m_s3)
    _check_limits(v_ref_m_s, a_ref_m_s2, None)
    k = v_max_m_s / v_ref_m_s
    return a_ref_m_s2 * k**2, (None if j_ref_m_s3 is None else j_ref_m_s3 * k**3)


def velocity_levels(v_min_m_s: float, v_max_m_s: float, n_levels: int) -> np.ndarray:
    """``n_levels`` log-spaced speeds from ``v_min_m_s`` to ``v_max_m_s`` [m/s], ascending.

    Parameters
    ----------
    v_min_m_s, v_max_m_s : float
        Lowest and highest speed [m/s], ``0 < v_min <= v_max``.
    n_levels : int
        Number of speeds, >= 1 (a single level is ``v_min``).

    Returns
    -------
    numpy.ndarray
        ``numpy.geomspace(v_min, v_max, n_levels)``.

    Raises
    ------
    ValueError
        If a speed is not finite and > 0, ``v_min > v_max`` or ``n_levels < 1``.
    """
    _check_limits(v_min_m_s, v_max_m_s, None)
    if v_min_m_s > v_max_m_s:
        raise ValueError(f"v_min_m_s ({v_min_m_s}) must be <= v_max_m_s ({v_max_m_s})")
    if int(n_levels) != n_levels or n_levels < 1:
        raise ValueError(f"n_levels must be an integer >= 1, got {n_levels!r}")
    return np.geomspace(v_min_m_s, v_max_m_s, int(n_levels))


def _segment_schedule(
    v_min_m_s: float,
    v_max_m_s: float,
    n_levels: int,
    dwell_s: float,
    stroke_m: tuple[float, float],
    a_max_m_s2: float,
    j_max_m_s3: float | None,
    rest_s: float,
    start_s: float,
    initial_m: float,
) -> tuple[list[tuple[float, float, float, _Move]], float]:
    """Moves ``(t0, p0, p1, move)`` of :func:`velocity_segments` and its end time."""
    levels = velocity_levels(v_min_m_s, v_max_m_s, n_levels)
    _check_limits(a_max_m_s2, a_max_m_s2, j_max_m_s3)
    lo, hi = (float(x) for x in stroke_m)
    values = (dwell_s, rest_s, start_s, lo, hi, initial_m)
    if not all(math.isfinite(x) for x in values):
        raise ValueError("dwell_s, rest_s, start_s, stroke_m and initial_m must be finite")
    if not (dwell_s > 0.0 and rest_s >= 0.0 and start_s >= 0.0):
        raise ValueError("dwell_s must be > 0, rest_s and start_s >= 0")
    if not lo < hi:
        raise ValueError(f"stroke_m: low ({lo}) must be < high ({hi})")
    moves: list[tuple[float, float, float, _Move]] = []
    t0, p0 = float(start_s), float(initial_m)
    if p0 != lo:  # approach the low end of the stroke at the highest speed
        move = _move_segments(lo - p0, levels[-1], a_max_m_s2, j_max_m_s3)
        moves.append((t0, p0, lo, move))
        t0 += move.duration + rest_s
    for v in levels.tolist():
        d_ramps = _move_segments(math.inf, v, a_max_m_s2, j_max_m_s3)
        t_j, t_a = d_ramps.t_j, d_ramps.t_a
        ramps = v * (2.0 * t_j + t_a)  # travel to reach v and brake again
        if ramps >= hi - lo:
            raise ValueError(
                f"stroke_m: {hi - lo:.3g} m is too short to cruise at {v:.3g} m/s "
                f"(speeding up and braking take {ramps:.3g} m); raise a_max or the stroke"
            )
        distance = min(hi - lo, ramps + v * dwell_s)
        move = _move_segments(distance, v, a_max_m_s2, j_max_m_s3)
        for a, b in ((lo, lo + distance), (lo + distance, lo)):
            moves.append((t0, a, b, move))
            t0 += move.duration + rest_s
    return moves, t0


def velocity_segments_duration(
    v_min_m_s: float,
    v_max_m_s: float,
    n_levels: int,
    dwell_s: float,
    stroke_m: tuple[float, float],
    a_max_m_s2: float,
    j_max_m_s3: float | None = None,
    rest_s: float = 0.0,
    start_s: float = 0.0,
    initial_m: float | None = None,
) -> float:
    """Absolute time [s] at which the last segment of :func:`velocity_segments` has ended.

    Parameters
    ----------
    v_min_m_s, v_max_m_s, n_levels, dwell_s, stroke_m, a_max_m_s2, j_max_m_s3, rest_s,
    start_s, initial_m
        As for :func:`velocity_segments`.

    Returns
    -------
    float
        End time [s] of the last move plus its rest (it includes ``start_s``).

    Raises
    ------
    ValueError
        As for :func:`velocity_segments`.
    """
    init = stroke_m[0] if initial_m is None else initial_m
    return _segment_schedule(
        v_min_m_s,
        v_max_m_s,
        n_levels,
        dwell_s,
        stroke_m,
        a_max_m_s2,
        j_max_m_s3,
        rest_s,
        start_s,
        init,
    )[1]


def velocity_segments(
    t: np.ndarray,
    v_min_m_s: float,
    v_max_m_s: float,
    n_levels: int,
    dwell_s: float,
    stroke_m: tuple[float, float],
    a_max_m_s2: float,
    j_max_m_s3: float | None = None,
    rest_s: float = 0.0,
    start_s: float = 0.0,
    initial_m: float | None = None,
) -> Profile:
    """Constant-velocity segments in both directions over log-spaced speeds.

    For each speed ``v`` of :func:`velocity_levels` (ascending) the reference moves up from
    the low end of the stroke, cruising at ``+v``, rests, and moves back down at ``-v``,
    then rests again. Each move is the time-optimal rest-to-rest move of
    :func:`multi_step` with ``v_max = v``, so it is jerk limited (acceleration limited if
    ``j_max_m_s3`` is None) and the reference has analytic derivatives.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    v_min_m_s, v_max_m_s : float
        Lowest and highest cruise speed [m/s].
    n_levels : int
        Number of log-spaced speeds.
    dwell_s : float
        Wanted cruise time per direction and speed [s], > 0. Where ``v * dwell_s`` plus
        the ramps would leave the stroke, the move spans the whole stroke and the cruise
        is shorter: ``(stroke - ramps) / v``.
    stroke_m : (float, float)
        ``(low, high)`` positions [m] between which every segment stays.
    a_max_m_s2 : float
        Acceleration limit [m/s^2], > 0.
    j_max_m_s3 : float or None, optional
        Jerk limit [m/s^3], > 0, or None for trapezoids.
    rest_s : float, optional
        Hold after each move [s], >= 0, default 0.
    start_s : float, optional
        Time of the first move [s], default 0.
    initial_m : float or None, optional
        Position before the first move [m]; default the low end of the stroke. Any other
        value adds an approach move to the low end at ``v_max_m_s``.

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Raises
    ------
    ValueError
        If a limit is not finite and > 0, the stroke is empty, or it is too short to reach
        a speed and brake again.

    Notes
    -----
    The experiment that identifies the Stribeck friction of Eq. (3): at constant velocity
    ``z_ddot = 0``, so by Eq. (1) the effort ``k_m k_r u`` equals ``c z + d z_dot + F_r``
    and the steady-state effort over the speeds traces the Stribeck curve in both
    directions (:mod:`npmdm_cli.identification`). The thesis (Section 1.4.2, Chapter 6)
    asks for this identification but gives no experiment; the layout here is ours.
    """
    t = np.asarray(t, dtype=float)
    init = float(stroke_m[0]) if initial_m is None else float(initial_m)
    moves, _ = _segment_schedule(
        v_min_m_s,
        v_max_m_s,
        n_levels,
        dwell_s,
        stroke_m,
        a_max_m_s2,
        j_max_m_s3,
        rest_s,
        start_s,
        init,
    )
    out = (np.full(t.shape, init), np.zeros(t.shape), np.zeros(t.shape))
    for t0, p0, p1, move in moves:
        _write_move(t, t0, p0, p1, move, out)
    return out
