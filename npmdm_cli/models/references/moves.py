"""Time-optimal rest-to-rest moves (Section 5.2): the building block of every step reference.

A move is bounded by v_max, a_max and, optionally, the jerk j_max: a seven-segment S-curve
(jerk-limited) or a three-segment trapezoid (acceleration-limited, ``j_max=None``). The
default limits reproduce the peak velocities Section 5.2 reports (see the comments on
:data:`DEFAULT_A_MAX_M_S2` and :data:`DEFAULT_J_MAX_M_S3`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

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
#: Exponents of the default scaling law of :func:`scaled_limits` (a ~ v^2, j ~ v^3).
DEFAULT_ACCEL_EXPONENT = 2
DEFAULT_JERK_EXPONENT = 3


class Move(NamedTuple):
    """Segment times of one rest-to-rest move (all durations >= 0)."""

    t_j: float  # duration of each of the four jerk ramps (0 for a trapezoid)
    t_a: float  # duration of each of the two constant-acceleration segments
    t_v: float  # duration of the cruise segment
    a_peak: float  # acceleration reached [m/s^2]
    v_peak: float  # velocity reached [m/s]

    @property
    def duration(self) -> float:
        return 4.0 * self.t_j + 2.0 * self.t_a + self.t_v


def check_limits(v_max: float, a_max: float, j_max: float | None) -> None:
    for name, value in (("v_max_m_s", v_max), ("a_max_m_s2", a_max), ("j_max_m_s3", j_max)):
        if value is None:
            continue
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


def move_segments(distance: float, v_max: float, a_max: float, j_max: float | None) -> Move:
    """Segment times of a time-optimal rest-to-rest move over ``|distance|``.

    One helper serves both profiles: ``j_max=None`` is treated as an infinite jerk, so the
    jerk ramps last zero time and the S-curve reduces to the trapezoid.
    """
    d = abs(float(distance))
    if d == 0.0:
        return Move(0.0, 0.0, 0.0, 0.0, 0.0)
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
    return Move(t_j, t_a, t_v, a_peak, v_peak)


def write_move(t: np.ndarray, t0: float, p0: float, p1: float, move: Move, out: Profile) -> None:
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
    check_limits(v_max_m_s, a_max_m_s2, j_max_m_s3)
    if not math.isfinite(distance_m):
        raise ValueError(f"distance_m must be finite, got {distance_m!r}")
    return move_segments(distance_m, v_max_m_s, a_max_m_s2, j_max_m_s3).duration


def scaled_limits(
    v_max_m_s: float,
    v_ref_m_s: float = DEFAULT_V_MAX_M_S,
    a_ref_m_s2: float = DEFAULT_A_MAX_M_S2,
    j_ref_m_s3: float | None = DEFAULT_J_MAX_M_S3,
    accel_exponent: float = DEFAULT_ACCEL_EXPONENT,
    jerk_exponent: float = DEFAULT_JERK_EXPONENT,
) -> tuple[float, float | None]:
    """Acceleration and jerk limits for a step sped up to ``v_max_m_s``.

    Parameters
    ----------
    v_max_m_s : float
        Desired velocity limit [m/s], > 0.
    v_ref_m_s, a_ref_m_s2, j_ref_m_s3 : float, optional
        Reference limits to scale. The defaults are the Section 5.2 limits.
    accel_exponent, jerk_exponent : float, optional
        Exponents ``p_a`` and ``p_j`` of the scaling law, finite; default 2 and 3.

    Returns
    -------
    a_max_m_s2, j_max_m_s3 : float
        ``a_ref k^p_a`` and ``j_ref k^p_j`` with ``k = v_max / v_ref``; the jerk is None if
        ``j_ref_m_s3`` is None.

    Raises
    ------
    ValueError
        If a limit is not a finite number > 0, or an exponent is not finite.

    Notes
    -----
    Figures 53-54 shorten the transition time of a 10 mm step until the reached
    velocity is 1-5 mm/s, and "all the maximum velocities can be achieved by a step
    height of 10 mm". With the fixed default limits a 10 mm move peaks at about 2.8 mm/s.
    The default exponents (a by ``k^2``, j by ``k^3``) time-compress the profile by ``k``
    instead, so the distance needed to reach v_max stays what it is at ``v_ref``: 1.67 mm
    with the defaults. The thesis states neither law; other exponents are hypotheses a
    calibration can fit (exponents 0 are the fixed limits).
    """
    check_limits(v_max_m_s, a_ref_m_s2, j_ref_m_s3)
    check_limits(v_ref_m_s, a_ref_m_s2, None)
    for name, value in (("accel_exponent", accel_exponent), ("jerk_exponent", jerk_exponent)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    k = v_max_m_s / v_ref_m_s
    try:
        a = a_ref_m_s2 * k**accel_exponent
        j = None if j_ref_m_s3 is None else j_ref_m_s3 * k**jerk_exponent
    except OverflowError:
        raise ValueError(
            f"scaling: (v_max / v_ref)^exponent overflows at v_max_m_s {v_max_m_s!r}"
        ) from None
    check_limits(v_max_m_s, a, j)  # a law can still underflow to 0
    return a, j
