"""The ``velocity_segments`` reference: cruise speeds, stroke, derivatives, duration, errors."""

from __future__ import annotations

import numpy as np
import pytest

from npmdm_cli.models.references.segments import (
    velocity_levels,
    velocity_segments,
    velocity_segments_duration,
)

LEVELS = dict(v_min_m_s=1e-4, v_max_m_s=5e-3, n_levels=5, dwell_s=0.5)
STROKE = (3.75e-3, 5.25e-3)
LIMITS = dict(a_max_m_s2=0.1, j_max_m_s3=5.0, rest_s=0.1, start_s=0.2)


def profile(n_per_s: int = 20_000, **kw):
    args = {**LEVELS, "stroke_m": STROKE, **LIMITS, **kw}
    end = velocity_segments_duration(**args)
    t = np.linspace(0.0, end + 0.5, int((end + 0.5) * n_per_s) + 1)
    return t, velocity_segments(t, **args), end


def test_levels_are_log_spaced() -> None:
    v = velocity_levels(1e-5, 1e-2, 4)
    np.testing.assert_allclose(v, [1e-5, 1e-4, 1e-3, 1e-2], rtol=1e-12)


def test_every_level_cruises_both_ways_inside_the_stroke() -> None:
    t, (r, rd, _), _ = profile()
    assert r.min() >= STROKE[0] - 1e-15 and r.max() <= STROKE[1] + 1e-15
    speeds = velocity_levels(LEVELS["v_min_m_s"], LEVELS["v_max_m_s"], LEVELS["n_levels"])
    for v in speeds:
        for sgn in (1.0, -1.0):
            cruise = np.isclose(rd, sgn * v, rtol=1e-9, atol=0.0)
            assert cruise.any(), f"no cruise at {sgn * v}"
    # each cruise lasts dwell_s unless the stroke is shorter (then stroke minus ramps)
    dt = t[1] - t[0]
    low = np.isclose(rd, speeds[0], rtol=1e-9, atol=0.0).sum() * dt
    assert low == pytest.approx(LEVELS["dwell_s"], abs=2 * dt)
    high = np.isclose(rd, speeds[-1], rtol=1e-9, atol=0.0).sum() * dt
    assert high < LEVELS["dwell_s"]


def test_derivatives_match_finite_differences() -> None:
    t, (r, rd, rdd), _ = profile(n_per_s=50_000)
    dt = t[1] - t[0]
    np.testing.assert_allclose((r[2:] - r[:-2]) / (2 * dt), rd[1:-1], atol=1e-9)
    # the jerk-limited acceleration is continuous: central differences within j dt
    np.testing.assert_allclose((rd[2:] - rd[:-2]) / (2 * dt), rdd[1:-1], atol=5.0 * dt * 2)


def test_holds_the_low_end_after_the_last_segment() -> None:
    t, (r, rd, rdd), end = profile()
    after = t >= end
    assert np.all(r[after] == STROKE[0]) and np.all(rd[after] == 0) and np.all(rdd[after] == 0)


def test_approach_move_from_another_initial_position() -> None:
    t, (r, _, _), _ = profile(initial_m=0.0)
    assert r[0] == 0.0
    assert r.max() <= STROKE[1] + 1e-15


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        (dict(stroke_m=(0.0, 1e-5)), "too short to cruise"),
        (dict(stroke_m=(1e-3, 1e-3)), "must be < high"),
        (dict(v_min_m_s=1e-2), "must be <= v_max_m_s"),
        (dict(n_levels=0), "n_levels"),
        (dict(dwell_s=0.0), "dwell_s must be > 0"),
    ],
)
def test_invalid_schedules_raise(kw, message) -> None:
    args = {**LEVELS, "stroke_m": STROKE, **LIMITS, **kw}
    with pytest.raises(ValueError, match=message):
        velocity_segments(np.linspace(0, 1, 11), **args)


def test_schema_rejects_an_infeasible_stroke() -> None:
    from pydantic import ValidationError

    from npmdm_cli.models.references.kinds import VelocitySegmentsReference

    ok = VelocitySegmentsReference(kind="velocity_segments")
    assert ok.n_levels == 14
    with pytest.raises(ValidationError, match="too short to cruise"):
        VelocitySegmentsReference(kind="velocity_segments", stroke_m=(0.0, 1e-4))
