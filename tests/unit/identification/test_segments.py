"""Constant-velocity windows and steady forces on an analytic log (Eq. 1 at z_ddot = 0)."""

from __future__ import annotations

import numpy as np
import pytest

from npmdm_cli.identification.segments import SegmentOptions, steady_forces
from npmdm_cli.identification.stribeck import stribeck_model
from npmdm_cli.models.references.segments import (
    velocity_levels,
    velocity_segments,
    velocity_segments_duration,
)

TRUE = np.array([2.5, 5.0, 0.2, 0.2, 1.0, 0.0])
G, C, D = 9.0, 350.0, 15.0  # k_m k_r, c, d of Table 10
CONTINUOUS = SegmentOptions(hold_samples=0.0)  # u is not held: no half-sample shift


def analytic_log(noise_m: float = 0.0, seed: int = 0):
    """y follows the reference exactly and u is the effort Eq. (1) needs (plus m r_ddot)."""
    ts = 1e-4
    args = (2e-4, 3e-3, 5, 0.6, (3.75e-3, 5.25e-3), 0.1, 5.0, 0.1)
    t = np.arange(0.0, velocity_segments_duration(*args) + 0.2, ts)
    r, rd, rdd = velocity_segments(t, *args)
    force = 1.7 * rdd + C * r + D * rd + np.where(rd != 0, stribeck_model(TRUE, rd), 0.0)
    y = r + np.random.default_rng(seed).normal(0.0, noise_m, t.size) if noise_m else r
    return t, r, y, force / G, rd


@pytest.mark.parametrize("use_r", [True, False])
def test_windows_and_forces_of_an_exact_log(use_r) -> None:
    t, r, y, u, _ = analytic_log()
    sf = steady_forces(
        t, y, u, force_gain_N=G, damping_N_s_per_m=D, r=r if use_r else None, options=CONTINUOUS
    )
    used = sf.used
    assert len(used) == 10  # 5 speeds, both ways
    assert sf.stiffness_fitted and sf.stiffness_N_per_m == pytest.approx(C, rel=1e-6)
    want = stribeck_model(TRUE, used["velocity_m_s"].to_numpy())
    np.testing.assert_allclose(used["force_N"], want, rtol=0, atol=1e-6)
    levels = velocity_levels(2e-4, 3e-3, 5)
    np.testing.assert_allclose(np.sort(np.abs(used["velocity_m_s"]))[::2], levels, rtol=1e-6)


def test_given_stiffness_is_used_as_is() -> None:
    t, r, y, u, _ = analytic_log()
    sf = steady_forces(t, y, u, force_gain_N=G, stiffness_N_per_m=300.0, r=r)
    assert not sf.stiffness_fitted and sf.stiffness_N_per_m == 300.0


def test_unsteady_windows_are_rejected_with_a_reason() -> None:
    t, r, y, u, _ = analytic_log()
    wobble = y + 2e-7 * np.sin(2 * np.pi * 30 * t)  # velocity ripple of 27 um/s RMS
    sf = steady_forces(t, wobble, u, force_gain_N=G, r=r)
    seg = sf.segments
    shaky = seg["ripple"] > SegmentOptions().ripple_max
    assert shaky.any() and (~shaky).any()  # the slow windows shake, the fast ones do not
    assert (
        np.abs(seg.loc[shaky, "velocity_m_s"]).max() < np.abs(seg.loc[~shaky, "velocity_m_s"]).min()
    )
    assert (seg["used"] == ~shaky).all()
    assert seg.loc[shaky, "reason"].str.contains("not steady").all()
    with pytest.raises(ValueError, match="none of the 10 windows is steady"):
        steady_forces(t, y + 2e-6 * np.sin(2 * np.pi * 30 * t), u, force_gain_N=G, r=r)


def test_noise_of_1nm_moves_the_forces_by_less_than_a_millinewton() -> None:
    t, r, y, u, _ = analytic_log(noise_m=1e-9)
    sf = steady_forces(t, y, u, force_gain_N=G, damping_N_s_per_m=D, r=r, options=CONTINUOUS)
    want = stribeck_model(TRUE, sf.used["velocity_m_s"].to_numpy())
    np.testing.assert_allclose(sf.used["force_N"], want, atol=1e-3)


def test_a_log_without_motion_has_no_window() -> None:
    t = np.arange(0, 1, 1e-4)
    with pytest.raises(ValueError, match="no constant-velocity segment"):
        steady_forces(t, np.zeros_like(t), np.zeros_like(t), force_gain_N=G,
                      options=SegmentOptions())  # fmt: skip


def test_the_hold_shift_is_c_ts_over_2_times_v() -> None:
    t, r, y, u, _ = analytic_log()
    a = steady_forces(t, y, u, force_gain_N=G, r=r, options=CONTINUOUS).used
    b = steady_forces(t, y, u, force_gain_N=G, r=r).used
    np.testing.assert_allclose(a["force_N"] - b["force_N"], C * 0.5e-4 * a["velocity_m_s"],
                               rtol=1e-6)  # fmt: skip
