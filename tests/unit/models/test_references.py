"""Tests for npmdm_cli.models.references (reference trajectories with analytic derivatives)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from npmdm_cli.models.references.moves import (
    DEFAULT_A_MAX_M_S2,
    DEFAULT_J_MAX_M_S3,
    DEFAULT_V_MAX_M_S,
    move_duration,
    scaled_limits,
)
from npmdm_cli.models.references.periodic import constant, scaled_sine, sine, unit_sine
from npmdm_cli.models.references.steps import double_step, multi_step, multi_step_duration

EPS = np.finfo(float).eps
A0, J0, V0 = DEFAULT_A_MAX_M_S2, DEFAULT_J_MAX_M_S3, DEFAULT_V_MAX_M_S


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


distances = st.tuples(st.sampled_from([-1.0, 1.0]), log_uniform(1e-8, 2e-2)).map(
    lambda sd: sd[0] * sd[1]
)
v_maxs = log_uniform(1e-4, 1e-2)
a_maxs = log_uniform(1e-4, 1.0)
j_maxs = st.one_of(st.none(), log_uniform(1e-4, 1e2))


def central(y: np.ndarray, dt: float) -> np.ndarray:
    """Central finite difference on the interior samples."""
    return (y[2:] - y[:-2]) / (2.0 * dt)


def single_move(d, v, a, j, n=20001, pre=0.1, post=0.1, initial=0.0):
    """Sample one move starting at t=0 on a uniform grid that straddles both ends."""
    T = move_duration(d, v, a, j)
    t = np.linspace(-pre * T, (1.0 + post) * T, n)
    return T, t, multi_step(t, [initial + d], 0.0, v, a, j, initial_m=initial)


# --------------------------------------------------------------------------- sine, constant


@given(
    amp=log_uniform(1e-9, 1e-2),
    f=log_uniform(1e-2, 1e2),
    phase=st.floats(-math.pi, math.pi),
    offset=st.floats(-1e-2, 1e-2),
)
def test_sine_derivatives_match_finite_differences(amp, f, phase, offset):
    t = np.linspace(0.0, 2.0 / f, 4001)
    dt = t[1] - t[0]
    r, rd, rdd = sine(t, amp, f, phase, offset)
    w = 2.0 * math.pi * f
    # central-difference truncation error <= dt^2/6 max|r'''|, plus rounding.
    tol_v = amp * w**3 * dt**2 / 6.0 + 10.0 * EPS * (abs(offset) + amp) / dt
    tol_a = amp * w**4 * dt**2 / 6.0 + 10.0 * EPS * amp * w / dt
    np.testing.assert_allclose(central(r, dt), rd[1:-1], rtol=0.0, atol=tol_v)
    np.testing.assert_allclose(central(rd, dt), rdd[1:-1], rtol=0.0, atol=tol_a)


def test_sine_values():
    t = np.array([0.0, 0.25, 0.5])
    r, rd, rdd = sine(t, 2.0, 1.0, 0.0, 1.0)
    np.testing.assert_allclose(r, [1.0, 3.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(rd, [4.0 * math.pi, 0.0, -4.0 * math.pi], atol=1e-12)
    np.testing.assert_allclose(rdd, [0.0, -8.0 * math.pi**2, 0.0], atol=1e-12)
    assert all(x.dtype == np.float64 and x.shape == t.shape for x in (r, rd, rdd))


def test_sine_from_its_unit_sine_is_the_closed_form_bit_for_bit():
    """A sweep shares :func:`unit_sine` over its amplitudes (``study.packing``): each
    amplitude's :func:`scaled_sine` equals the closed form evaluated from scratch."""
    t = np.arange(150_000) * 1e-4
    unit = unit_sine(t, 0.2, 0.3)
    for amp, offset in ((5e-8, 0.0), (5e-3, 1e-4), (1e-6, -2e-6)):
        w = 2.0 * math.pi * 0.2
        arg = w * t + 0.3
        want = (offset + amp * np.sin(arg), amp * w * np.cos(arg), -amp * w * w * np.sin(arg))
        got = scaled_sine(unit, amp, offset)
        for x, y in zip(got, want, strict=True):
            assert x.tobytes() == y.tobytes()
        direct = sine(t, amp, 0.2, 0.3, offset)
        assert all(x.tobytes() == y.tobytes() for x, y in zip(direct, want, strict=True))
    assert scaled_sine(unit, 1.0)[0] is not unit.sin  # new arrays: the unit stays shared


def test_constant():
    t = np.linspace(0.0, 1.0, 7)
    r, rd, rdd = constant(t, -2.5e-3)
    assert np.all(r == -2.5e-3) and not rd.any() and not rdd.any()
    assert all(x.dtype == np.float64 and x.shape == t.shape for x in (r, rd, rdd))


# ---------------------------------------------------------------------- single-move laws


@settings(max_examples=150, deadline=None)
@given(d=distances, v=v_maxs, a=a_maxs, j=j_maxs, initial=st.floats(-1e-2, 1e-2))
def test_move_respects_limits_and_arrives_exactly(d, v, a, j, initial):
    T, t, (r, rd, rdd) = single_move(d, v, a, j, initial=initial)
    target = initial + d
    assert np.all(np.abs(rd) <= v * (1.0 + 1e-9))
    assert np.all(np.abs(rdd) <= a * (1.0 + 1e-9))
    before, after = t < 0.0, t >= T
    assert np.all(r[before] == initial) and not rd[before].any() and not rdd[before].any()
    assert np.all(r[after] == target) and not rd[after].any() and not rdd[after].any()
    # Rest-to-rest moves are monotone and never overshoot.
    step = np.diff(r) * math.copysign(1.0, d)
    assert np.all(step >= -4.0 * EPS * (abs(initial) + abs(d)))
    lo, hi = sorted((initial, target))
    assert np.all((r >= lo - 4 * EPS * abs(lo)) & (r <= hi + 4 * EPS * abs(hi)))


@settings(max_examples=150, deadline=None)
@given(d=distances, v=v_maxs, a=a_maxs, j=j_maxs)
def test_move_derivatives_match_finite_differences(d, v, a, j):
    T, t, (r, rd, rdd) = single_move(d, v, a, j)
    dt, t_max = t[1] - t[0], np.max(np.abs(t))
    # Rounding: of r and rd themselves, and of the sample times (eps |t|) times the slope.
    rounding_v = 10.0 * EPS * (abs(d) + v * t_max) / dt
    rounding_a = 10.0 * EPS * (v + a * t_max) / dt
    if j is None:
        # r''' is a Dirac pulse at each acceleration jump: the error is <= a dt / 2 there.
        tol_v = a * dt + rounding_v
        np.testing.assert_allclose(central(r, dt), rd[1:-1], rtol=0.0, atol=tol_v)
        # Away from the acceleration jumps (closed-form times) rd is linear: exact FD.
        t_a = min(v / a, math.sqrt(abs(d) / a))
        jumps = np.array([0.0, t_a, T - t_a, T])
        smooth = ~np.any((t[:-2, None] <= jumps) & (jumps <= t[2:, None]), axis=1)
        np.testing.assert_allclose(
            central(rd, dt)[smooth], rdd[1:-1][smooth], rtol=0.0, atol=rounding_a
        )
    else:
        # |r'''| <= j everywhere, and r'''' is a Dirac pulse at each jerk switch.
        tol_v = j * dt**2 / 6.0 + rounding_v
        tol_a = j * dt + rounding_a
        np.testing.assert_allclose(central(r, dt), rd[1:-1], rtol=0.0, atol=tol_v)
        np.testing.assert_allclose(central(rd, dt), rdd[1:-1], rtol=0.0, atol=tol_a)


@settings(max_examples=150, deadline=None)
@given(d=distances, v=v_maxs, a=a_maxs, j=j_maxs)
def test_velocity_and_acceleration_are_continuous(d, v, a, j):
    T, t, (r, rd, rdd) = single_move(d, v, a, j)
    dt, t_max = t[1] - t[0], np.max(np.abs(t))
    # A jump in velocity would exceed what the acceleration limit allows in one sample.
    dv = np.max(np.abs(np.diff(rd)))
    assert dv <= a * dt * (1.0 + 1e-6) + 10.0 * EPS * (v + a * t_max)
    if j is not None:
        # Finite-difference jerk of rdd, i.e. continuity of the acceleration.
        jerk = np.max(np.abs(np.diff(rdd))) / dt
        assert jerk <= j * (1.0 + 1e-6) + 10.0 * EPS * (a + j * t_max) / dt


@settings(max_examples=150, deadline=None)
@given(d=distances, v=v_maxs, a=a_maxs, j=j_maxs)
def test_move_duration_is_when_the_profile_arrives(d, v, a, j):
    T = move_duration(d, v, a, j)
    assert T > 0.0
    assert move_duration(-d, v, a, j) == T
    t = np.array([0.5 * T, T * (1.0 - 1e-3), T * (1.0 - 1e-9), T, 1.5 * T])
    r, rd, _ = multi_step(t, [d], 0.0, v, a, j)
    s = math.copysign(1.0, d)
    assert s * (d - r[0]) > 0.0 and s * (d - r[1]) > 0.0  # still moving before T
    assert s * rd[0] > 0.0 and s * rd[1] > 0.0
    # Position is continuous at arrival (the hold hides no jump), then exactly held.
    assert abs(r[2] - d) <= 1e-9 * T * v + 10.0 * EPS * abs(d)
    assert r[3] == d and r[4] == d


@settings(max_examples=100, deadline=None)
@given(d=distances, v=v_maxs, a=a_maxs, j=st.none() | log_uniform(1e-4, 1e2))
def test_faster_limits_never_slow_a_move(d, v, a, j):
    T = move_duration(d, v, a, j)
    assert move_duration(d, 2.0 * v, a, j) <= T * (1.0 + 1e-12)
    assert move_duration(d, v, 2.0 * a, j) <= T * (1.0 + 1e-12)
    if j is not None:
        assert move_duration(d, v, a, 2.0 * j) <= T * (1.0 + 1e-12)
        assert move_duration(d, v, a, None) <= T * (1.0 + 1e-12)


@pytest.mark.parametrize(
    ("d", "v", "a", "j", "expected"),
    [
        # trapezoid reaching v: d/v + v/a
        (1e-2, 1e-3, 1e-3, None, 10.0 + 1.0),
        # triangle: 2 sqrt(d/a)
        (1e-4, 1e-3, 1e-3, None, 2.0 * math.sqrt(0.1)),
        # full S-curve: d/v + v/a + a/j
        (1e-2, 1e-3, 1e-3, 1.5e-3, 10.0 + 1.0 + 1.0 / 1.5),
        # jerk-only S-curve, v reached: d/v + 2 sqrt(v/j)
        (1e-2, 1e-3, 1.0, 1e-3, 10.0 + 2.0),
        # jerk-only S-curve, too short for v: 4 (d / 2j)^(1/3)
        (2e-6, 1e-3, 1.0, 1e-3, 4.0 * 1e-1),
    ],
)
def test_move_duration_closed_forms(d, v, a, j, expected):
    assert move_duration(d, v, a, j) == pytest.approx(expected, rel=1e-12)


def test_zero_distance_move():
    assert move_duration(0.0, 1e-3, 1e-3, 1e-3) == 0.0
    t = np.linspace(0.0, 2.0, 11)
    r, rd, rdd = multi_step(t, [1e-3, 1e-3], 0.5, 1e-3, 1e-3, initial_m=1e-3)
    assert np.all(r == 1e-3) and not rd.any() and not rdd.any()


def test_trapezoid_short_move_peaks_at_sqrt_da():
    d, a = 1e-4, 1e-3
    _, _, (_, rd, _) = single_move(d, 1.0, a, None, n=200001)
    assert np.max(rd) == pytest.approx(math.sqrt(d * a), rel=1e-4)


# ------------------------------------------------------------------- multi and double step


def test_multi_step_schedule_and_holds():
    # Thesis Figure 51: start at 1 mm (not at absolute zero) and visit negative positions.
    waypoints, dwells, start = [3e-3, -1e-3, 0.5e-3, -2e-3], [1.0, 0.5, 2.0, 1.5], 0.7
    kw = dict(v_max_m_s=V0, a_max_m_s2=A0, j_max_m_s3=J0, start_s=start, initial_m=1e-3)
    t_end = multi_step_duration(waypoints, dwells, **kw)
    t = np.linspace(0.0, t_end + 1.0, 50001)
    r, rd, rdd = multi_step(t, waypoints, dwells, **kw)

    assert np.all(r[t < start] == 1e-3)
    t0, p0 = start, 1e-3
    for p1, dwell in zip(waypoints, dwells, strict=True):
        T = move_duration(p1 - p0, V0, A0, J0)
        hold = (t >= t0 + T) & (t < t0 + T + dwell)
        assert hold.any()
        assert np.all(r[hold] == p1) and not rd[hold].any() and not rdd[hold].any()
        moving = (t > t0) & (t < t0 + T)
        assert np.all(rd[moving] * (p1 - p0) > 0.0)
        t0, p0 = t0 + T + dwell, p1
    assert t0 == pytest.approx(t_end, rel=1e-15)
    assert np.all(r[t >= t_end - dwells[-1]] == waypoints[-1])
    assert np.all(np.abs(rd) <= V0 * (1 + 1e-9)) and np.all(np.abs(rdd) <= A0 * (1 + 1e-9))


def test_scalar_dwell_equals_repeated_dwell():
    t = np.linspace(0.0, 30.0, 3001)
    a = multi_step(t, [1e-3, -1e-3, 0.0], 0.8, V0, A0, J0, start_s=0.3)
    b = multi_step(t, [1e-3, -1e-3, 0.0], [0.8, 0.8, 0.8], V0, A0, J0, start_s=0.3)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)


def test_zero_dwell_chains_moves_smoothly():
    # Back-to-back moves with no dwell stay continuous across the junction.
    t = np.linspace(0.0, 12.0, 120001)
    dt = t[1] - t[0]
    r, rd, rdd = multi_step(t, [1e-3, 2e-3], 0.0, V0, A0, J0)
    assert np.max(np.abs(np.diff(rd))) <= A0 * dt * (1 + 1e-6)
    assert np.max(np.abs(np.diff(rdd))) <= J0 * dt * (1 + 1e-6)


def test_double_step_is_multi_step_up_and_down():
    t = np.linspace(-1.0, 20.0, 4001)
    a = double_step(t, 1e-3, [1.0, 2.0], V0, A0, J0, start_s=0.5)
    b = multi_step(t, [1e-3, 0.0], [1.0, 2.0], V0, A0, J0, start_s=0.5, initial_m=0.0)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert a[0].max() == 1e-3 and a[0][-1] == 0.0 and a[0][0] == 0.0


def test_accepts_any_array_like_time():
    r, rd, rdd = double_step([0.0, 1.0, 2.0], 1e-5, 1.0, V0, A0, J0)
    assert r.shape == (3,) and r.dtype == np.float64


# ------------------------------------------------------------ thesis Section 5.2 statements


def peak_velocity(height_m: float, v_max: float = V0, a=A0, j=J0) -> tuple[float, float]:
    """Peak |velocity| of a double step and how long it stays within 1e-9 of the peak."""
    t_end = multi_step_duration([height_m, 0.0], 1.0, v_max, a, j)
    t = np.linspace(0.0, t_end, 400001)
    _, rd, _ = double_step(t, height_m, 1.0, v_max, a, j)
    vmax = np.max(np.abs(rd))
    plateau = np.count_nonzero(rd >= vmax * (1 - 1e-9)) * (t[1] - t[0])
    return vmax, plateau


def test_thesis_10um_double_step_peaks_below_0_05_mm_s():
    # Section 5.2 / Figure 79: "the maximum reached velocity is less than 0.05 mm/s".
    assert peak_velocity(10e-6)[0] < 0.05e-3


def test_thesis_1mm_double_step_peaks_below_0_75_mm_s():
    # Section 5.2 / Figure 80: "the maximum reached velocity is below 0.75 mm/s".
    assert peak_velocity(1e-3)[0] < 0.75e-3


def test_thesis_3mm_step_reaches_1_mm_s():
    # Section 5.2.1 / Figure 81: 1 mm/s is reached and held (about 1.5 s) for a 3 mm step.
    vmax, plateau = peak_velocity(3e-3)
    assert vmax == pytest.approx(1e-3, rel=1e-12)
    assert 1.0 < plateau < 2.0


def test_default_profile_is_jerk_limited_because_a_trapezoid_cannot_match_the_thesis():
    # sqrt(d a) < 0.05 mm/s at 10 um and v^2/a <= 3 mm are incompatible for any a.
    assert (0.05e-3) ** 2 / 10e-6 < V0**2 / 3e-3
    assert J0 is not None


@pytest.mark.parametrize("v_max", [1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3, 3.5e-3, 4e-3, 4.5e-3, 5e-3])
def test_thesis_velocity_sweep_10mm_reaches_each_v_max(v_max):
    # Figures 53-54 / Table 18: a 10 mm step at 1-5 mm/s reaches each maximum velocity.
    a, j = scaled_limits(v_max)
    vmax, plateau = peak_velocity(10e-3, v_max, a, j)
    assert vmax == pytest.approx(v_max, rel=1e-12)
    assert plateau > 0.0
    # Faster steps have shorter transition times (Figure 53).
    assert move_duration(10e-3, v_max, a, j) < move_duration(
        10e-3, 0.9 * v_max, *scaled_limits(0.9 * v_max)
    )


def test_scaled_limits_time_compresses_the_profile():
    a, j = scaled_limits(3.0 * V0)
    assert a == pytest.approx(9.0 * A0) and j == pytest.approx(27.0 * J0)
    assert scaled_limits(V0) == (A0, J0)
    assert scaled_limits(2 * V0, j_ref_m_s3=None)[1] is None
    # Distance to reach v_max is unchanged; a long move is shortened by exactly k.
    T1 = move_duration(1e-2, V0, A0, J0) - 1e-2 / V0
    T3 = move_duration(1e-2, 3 * V0, a, j) - 1e-2 / (3 * V0)
    assert T3 == pytest.approx(T1 / 3.0, rel=1e-12)


# ------------------------------------------------------------------------------ ValueError


GOOD = dict(v_max_m_s=1e-3, a_max_m_s2=1e-3, j_max_m_s3=1e-3)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        (dict(v_max_m_s=0.0), "v_max"),
        (dict(v_max_m_s=-1e-3), "v_max"),
        (dict(v_max_m_s=math.inf), "v_max"),
        (dict(a_max_m_s2=0.0), "a_max"),
        (dict(a_max_m_s2=-1.0), "a_max"),
        (dict(a_max_m_s2=math.nan), "a_max"),
        (dict(j_max_m_s3=0.0), "j_max"),
        (dict(j_max_m_s3=-1.0), "j_max"),
    ],
)
def test_invalid_limits_raise(changes, match):
    kw = GOOD | changes
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(ValueError, match=match):
        multi_step(t, [1e-3], 0.1, **kw)
    with pytest.raises(ValueError, match=match):
        multi_step_duration([1e-3], 0.1, **kw)
    with pytest.raises(ValueError, match=match):
        double_step(t, 1e-3, 0.1, **kw)
    with pytest.raises(ValueError, match=match):
        move_duration(1e-3, **kw)


@pytest.mark.parametrize(
    ("waypoints", "dwell", "match"),
    [
        ([], 0.1, "waypoints"),
        ([1e-3], -0.1, "dwell"),
        ([1e-3, 0.0], [0.1, -0.1], "dwell"),
        ([1e-3, 0.0], [0.1, 0.2, 0.3], "dwell"),
        ([1e-3, 0.0], math.nan, "dwell"),
        ([1e-3, math.inf], 0.1, "finite"),
    ],
)
def test_invalid_schedule_raises(waypoints, dwell, match):
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(ValueError, match=match):
        multi_step(t, waypoints, dwell, **GOOD)
    with pytest.raises(ValueError, match=match):
        multi_step_duration(waypoints, dwell, **GOOD)


def test_invalid_distance_and_scaling_raise():
    with pytest.raises(ValueError, match="distance"):
        move_duration(math.nan, **GOOD)
    with pytest.raises(ValueError, match="v_max"):
        scaled_limits(0.0)
