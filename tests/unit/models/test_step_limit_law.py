"""The step references' limit law and profile shape (models.references.kinds.StepLimitLaw).

The profile is checked against an independent computation (the acceleration integrated
twice with scipy's cumulative trapezoid), and by property: it reaches every waypoint, its
velocity stays within v_max and its acceleration within a_max, whatever law is drawn.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError
from scipy.integrate import cumulative_trapezoid

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.models.references.kinds import DoubleStepReference, MultiStepReference
from npmdm_cli.models.references.moves import (
    DEFAULT_A_MAX_M_S2,
    DEFAULT_J_MAX_M_S3,
    DEFAULT_V_MAX_M_S,
    scaled_limits,
)
from npmdm_cli.models.references.steps import double_step, multi_step
from npmdm_cli.study.packing import reference_signals

CONFIGS = Path(__file__).resolve().parents[3] / "configs"
A0, J0, V0 = DEFAULT_A_MAX_M_S2, DEFAULT_J_MAX_M_S3, DEFAULT_V_MAX_M_S


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


def step(**over) -> MultiStepReference:
    return MultiStepReference.model_validate(
        {"kind": "multi_step", "waypoints_m": [1.0e-2], "start_s": 0.5, **over}
    )


def sampled(ref: MultiStepReference, dt: float = 1.0e-4, tail_s: float = 0.5):
    """``t, r, rd, rdd`` over the whole reference and a tail."""
    _, end = ref.spec().schedule()
    t = np.arange(int(math.ceil((end + tail_s) / dt))) * dt
    return (t, *multi_step(t, ref.spec()))


# --------------------------------------------------------------------------- the law


def test_scaled_limits_is_the_power_law():
    a, j = scaled_limits(3e-3, 1e-3, 2e-3, 4e-3, 0.8, 1.7)
    assert a == pytest.approx(2e-3 * 3.0**0.8, rel=1e-15)
    assert j == pytest.approx(4e-3 * 3.0**1.7, rel=1e-15)


def test_zero_exponents_are_the_fixed_limits():
    assert scaled_limits(4e-3, V0, A0, J0, 0.0, 0.0) == (A0, J0)


@pytest.mark.parametrize("v", [1e-3, 1.5e-3, 2.5e-3, 5e-3])
def test_default_law_is_todays_scaling_bit_for_bit(v):
    k = v / V0
    assert step(v_max_m_s=v, limits="scaled").step_limits() == (A0 * k**2, J0 * k**3)
    assert step(v_max_m_s=v).step_limits() == (A0, J0)


def test_the_law_enters_the_configs_limits():
    ref = step(
        v_max_m_s=5e-3,
        limits="scaled",
        scaling={"a_ref_m_s2": 2.5e-3, "j_ref_m_s3": 3e-3, "accel_exponent": 0.8,
                 "jerk_exponent": 2.0},
    )  # fmt: skip
    a, j = ref.step_limits()
    assert a == pytest.approx(2.5e-3 * 5.0**0.8) and j == pytest.approx(3e-3 * 25.0)
    assert step(limits="fixed", scaling={"a_ref_m_s2": 2e-3}).step_limits() == (2e-3, J0)


def test_explicit_limits_override_the_law():
    ref = step(limits="scaled", a_max_m_s2=7e-3, scaling={"accel_exponent": 1.0})
    assert ref.step_limits() == (7e-3, J0)


def test_trapezoid_has_no_jerk_limit():
    assert step(profile="trapezoid").step_limits() == (A0, None)
    t, r, rd, rdd = sampled(step(profile="trapezoid"))
    jumps = np.abs(np.diff(rdd))
    assert jumps.max() == pytest.approx(A0)  # the acceleration jumps: no jerk limit


@pytest.mark.parametrize(
    ("over", "match"),
    [
        ({"scaling": {"accel_exponent": 1.0}}, "only with limits: scaled"),
        ({"scaling": {"jerk_exponent": 1.0}}, "only with limits: scaled"),
        ({"profile": "trapezoid", "j_max_m_s3": 1e-3}, "no jerk limit"),
        ({"limits": "scaled", "v_max_m_s": 5e-3, "scaling": {"accel_exponent": 1e6}}, "overflows"),
        ({"limits": "scaled", "v_max_m_s": 1e-4, "scaling": {"accel_exponent": 1e6}}, "a_max"),
        ({"scaling": {"a_ref_m_s2": 0.0}}, "greater than 0"),
        ({"scaling": {"bogus": 1.0}}, "Extra inputs"),
    ],
)
def test_bad_laws_are_config_errors(over, match):
    with pytest.raises(ValidationError, match=match):
        step(**over)


def test_double_step_takes_the_law_too():
    ref = DoubleStepReference.model_validate(
        {"kind": "double_step", "height_m": 1e-3, "scaling": {"a_ref_m_s2": 3e-3}}
    )
    assert ref.step_limits() == (3e-3, J0)
    assert list(ref.spec().waypoints_m) == [1e-3, 0.0]


# --------------------------------------------------------------------------- the profile


def test_profile_matches_the_integrated_acceleration():
    """r and r_dot against r_ddot integrated twice (an independent computation)."""
    ref = step(
        v_max_m_s=3e-3,
        limits="scaled",
        scaling={"a_ref_m_s2": 2e-3, "accel_exponent": 0.8, "jerk_exponent": 2.0},
    )
    t, r, rd, rdd = sampled(ref, dt=2e-5)
    v_int = cumulative_trapezoid(rdd, t, initial=0.0)
    r_int = cumulative_trapezoid(rd, t, initial=0.0)
    np.testing.assert_allclose(v_int, rd, rtol=0.0, atol=1e-3 * ref.v_max_m_s)
    np.testing.assert_allclose(r_int, r, rtol=0.0, atol=1e-6 * 1e-2)
    assert rd.max() == pytest.approx(ref.v_max_m_s, rel=1e-12)  # 10 mm reaches v_max


laws = st.fixed_dictionaries(
    {
        "a_ref_m_s2": log_uniform(5e-4, 2e-2),
        "j_ref_m_s3": log_uniform(1e-3, 2e-1),
        "accel_exponent": st.floats(0.0, 2.5),
        "jerk_exponent": st.floats(0.0, 4.0),
    }
)


@settings(max_examples=40, deadline=None)
@given(
    law=laws,
    v=log_uniform(2e-4, 5e-3),
    height=st.tuples(st.sampled_from([-1.0, 1.0]), log_uniform(1e-6, 1e-2)),
    profile=st.sampled_from(["s_curve", "trapezoid"]),
)
def test_profile_reaches_the_height_within_its_limits(law, v, height, profile):
    d = height[0] * height[1]
    ref = step(
        waypoints_m=[d, 0.0],
        dwell_s=0.2,
        v_max_m_s=v,
        limits="scaled",
        profile=profile,
        scaling=law,
    )
    a_max, _ = ref.step_limits()
    moves, _ = ref.spec().schedule()
    t0, _, _, up = moves[0]
    t = np.linspace(0.0, t0 + up.duration + 0.1, 20001)
    r, rd, rdd = multi_step(t, ref.spec())
    arrived = (t >= t0 + up.duration) & (t < t0 + up.duration + 0.1)
    np.testing.assert_array_equal(r[arrived], d)  # holds the height exactly
    assert np.abs(rd).max() <= v * (1.0 + 1e-12)
    assert np.abs(rdd).max() <= a_max * (1.0 + 1e-12)
    assert np.all(np.sign(rd[rd != 0.0]) == math.copysign(1.0, d))  # no overshoot


# --------------------------------------------------------------------------- the configs


@pytest.mark.parametrize(
    "name",
    ["table18_19_velocity_sweep", "table16_17_double_steps", "table16_17_multi_step",
     "reduced_step_5mm_s"],
)  # fmt: skip
def test_shipped_step_configs_keep_todays_profile_bit_for_bit(name):
    raw, _ = load_yaml(CONFIGS / f"{name}.yaml")
    raw.pop("sweep", None)  # the base point of the sweep
    cfg = ExperimentConfig.model_validate(raw)
    ref = cfg.reference
    if ref.kind not in ("multi_step", "double_step"):
        pytest.skip(f"{name}: not a step reference")
    t = np.arange(int(round(cfg.duration_s / cfg.sample_time_s))) * cfg.sample_time_s
    k = ref.v_max_m_s / V0
    a, j = (A0 * k**2, J0 * k**3) if ref.limits == "scaled" else (A0, J0)
    a = ref.a_max_m_s2 if ref.a_max_m_s2 is not None else a
    j = ref.j_max_m_s3 if ref.j_max_m_s3 is not None else j
    if ref.kind == "multi_step":
        old = multi_step(
            t, ref.waypoints_m, ref.dwell_s, ref.v_max_m_s, a, j, ref.start_s, ref.initial_m
        )
    else:
        old = double_step(t, ref.height_m, ref.dwell_s, ref.v_max_m_s, a, j, ref.start_s)
    for new, before in zip(reference_signals(cfg, t), old, strict=True):
        np.testing.assert_array_equal(new, before)


def test_a_law_whose_move_outlasts_the_run_is_a_config_error():
    raw, _ = load_yaml(CONFIGS / "table18_19_velocity_sweep.yaml")
    raw.pop("sweep")
    raw["reference"]["scaling"] = {"a_ref_m_s2": 2e-4}  # v/a = 5 s: 16.1 s > 14.667 s
    with pytest.raises(ValidationError, match="last move ends at 16.13 s, after duration_s 14.667"):
        ExperimentConfig.model_validate(raw)
    raw["reference"]["scaling"] = {"a_ref_m_s2": 1e-3}  # today's law, given: checked
    raw["duration_s"] = 5.0
    with pytest.raises(ValidationError, match="after duration_s 5"):
        ExperimentConfig.model_validate(raw)
    raw["reference"].pop("scaling")  # without a law, a run may still end during its move
    ExperimentConfig.model_validate(raw)
