"""The kernel's loop broken at the plant input, with the DOB of Eq. (32)-(34) and an actuator
lag: it is the kernel's (a linear simulation of it matches the compiled loop), ``L(z)`` is
``(K + Q P_n^-1) P / (1 - Q)``, its Nyquist plot counts the closed loop's unstable
eigenvalues, and its margins fall as the DOB cutoff nears the lag's pole."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal
from scipy.linalg import expm

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models.plant_setup import state_space
from npmdm_cli.study import simulation as S
from npmdm_cli.tuning.config import Margins as MarginsSpec
from npmdm_cli.tuning.margins import constraint_margins, kernel_margins
from npmdm_cli.tuning.sampled_loop import loop_of

NO_FRICTION = {"coulomb_N": 0.0, "static_N": 0.0, "viscous_N_s_per_m": 0.0}


def _cfg(lag=0.0, cutoff=1000.0, kind="classical", ud=0, yd=0, gain=1.0, force=0.0, t=0.05):
    return ExperimentConfig(
        duration_s=t,
        plant={"external_force_N": force, "friction": NO_FRICTION, "input_delay_samples": ud,
               "actuator": {"time_constant_s": lag, "gain_scale": gain}},
        sensor={"delay_samples": yd},
        dob={"kind": kind, "cutoff_rad_s": cutoff},
        controllers=["pi_sfc"],
        reference={"kind": "constant", "value_m": 0.0},
    )  # fmt: skip


@pytest.mark.parametrize(
    ("kw", "rtol"),
    [
        ({"kind": "none"}, 1e-9),
        ({"kind": "classical", "cutoff": 1846.0}, 1e-9),
        ({"kind": "classical", "cutoff": 1846.0, "lag": 4.1e-4, "gain": 0.83, "ud": 1, "yd": 1}, 1e-4),
        ({"kind": "snr", "cutoff": 1000.0, "lag": 1e-4, "ud": 2}, 1e-4),
    ],
)  # fmt: skip
def test_the_loop_is_the_one_the_kernel_closes(kw, rtol):
    """A constant force from rest: the compiled kernel's error against the closed loop of
    :func:`loop_of` stepped sample by sample (the force's ZOH column added); the lag's RK4
    substeps leave a few 1e-5."""
    f = 0.01
    cfg = _cfg(force=f, **kw)
    e = S.run(S.prepare(cfg, cfg.controllers[0], 0)).e
    loop = loop_of(cfg, cfg.controllers[0])
    p = cfg.plant.resolved()
    a, b, _, _ = state_space(p)
    lag = kw.get("lag", 0.0)
    nx = 3 if lag > 0 else 2
    ac = np.zeros((nx + 1, nx + 1))
    ac[:2, :2] = a
    if lag > 0:
        ac[:2, 2] = kw.get("gain", 1.0) * b[:, 0]
        ac[2, 2] = -1.0 / lag
    ac[1, nx] = 1.0 / p.mass_kg  # the force on the stage, held
    g = np.zeros(loop.closed_loop().shape[0])
    g[:nx] = expm(ac * loop.ts)[:nx, nx] * f
    acl, s, y = loop.closed_loop(), np.zeros(len(g)), []
    for _ in range(len(e)):
        y.append(loop.cp[0] @ s[: loop.ap.shape[0]])
        s = acl @ s + g
    assert np.abs(e).max() > 1e-9
    np.testing.assert_allclose(e, -np.array(y), rtol=0, atol=rtol * np.abs(e).max())


def _tf_at(ss: tuple, z: np.ndarray, col: int) -> np.ndarray:
    a, b, c, d = (np.asarray(m) for m in ss)
    return np.array([c[0] @ np.linalg.solve(zi * np.eye(len(a)) - a, b[:, col]) + d[0, col]
                     for zi in z])  # fmt: skip


def test_l_is_k_plus_q_over_p_n_times_p_over_one_minus_q():
    lag, gain, ud, yd = 4.1e-4, 0.83, 1, 2
    cfg = _cfg(lag=lag, cutoff=1846.0, ud=ud, yd=yd, gain=gain)
    loop = loop_of(cfg)
    ts = cfg.sample_time_s
    w = np.array([3.0, 100.0, 1000.0, 2440.0, 9000.0, 30000.0])
    z = np.exp(1j * w * ts)
    from npmdm_cli.study.designs import make_design
    from npmdm_cli.study.packing import filters

    k1, k2, k3 = make_design(cfg).k_tilde
    flt = filters(cfg)
    ga = _tf_at(tuple(flt.dv), z, 0)  # Eq. (4), Tustin
    kz = k1 + k2 * ga - k3 * ts / (z - 1.0)  # x_I[k+1] = x_I[k] - Ts y_k
    qpn = _tf_at(tuple(flt.dob), z, 0)  # Q P_n^-1 (Eq. 32-33)
    q = -_tf_at(tuple(flt.dob), z, 1)  # Q
    p = cfg.plant.resolved()
    m, c, d = p.mass_kg, p.stiffness_N_per_m, p.damping_N_s_per_m
    num = [gain * p.input_gain]  # P(s) = lambda b / (s^2 + d/m s + c/m) / (tau s + 1)
    den = np.polymul([1.0, d / m, c / m], [lag, 1.0])
    nd, dd, _ = signal.cont2discrete((num, den), ts, method="zoh")
    pz = np.polyval(np.ravel(nd), z) / np.polyval(dd, z) * z ** (-(ud + yd))
    expected = (kz + qpn) * pz / (1.0 - q)
    np.testing.assert_allclose(loop.frequency_response(w), expected, rtol=2e-6)  # tf: 5e-7


def _winding(loop, rho: float = 1.0 + 1e-5) -> int:
    """Counter-clockwise turns of ``1 + L`` about 0 along ``|z| = rho``."""
    th = np.logspace(-8, math.log10(math.pi), 6000)
    th = np.concatenate([[0.0], th, 2 * math.pi - th[::-1][1:], [2 * math.pi]])
    f = 1.0 + loop.response(rho * np.exp(1j * th))
    dphi = np.angle(f[1:] / f[:-1])
    assert np.abs(dphi).max() < 2.0  # the grid follows the curve
    return round(dphi.sum() / (2 * math.pi))


def test_nyquist_counts_the_closed_loops_unstable_eigenvalues():
    """Z_out = P_out - N (discrete Nyquist on ``|z| = 1+``): the open loop has no pole
    outside, so the closed loop has ``-N`` eigenvalues outside the unit circle."""
    seen = set()
    for cutoff in (300.0, 1000.0, 1846.0, 4000.0):
        for lag in (0.0, 4.1e-4, 1.5e-3):
            loop = loop_of(_cfg(lag=lag, cutoff=cutoff, ud=1))
            open_poles = np.concatenate([np.linalg.eigvals(loop.ap), np.linalg.eigvals(loop.ac)])
            assert np.abs(open_poles).max() <= 1.0 + 1e-12
            unstable = int((np.abs(np.linalg.eigvals(loop.closed_loop())) > 1.0).sum())
            assert unstable == -_winding(loop), (cutoff, lag)
            seen.add(unstable > 0)
            m = kernel_margins(_cfg(lag=lag, cutoff=cutoff, ud=1))
            assert (m.phase_deg == -math.inf) == (unstable > 0)
    assert seen == {True, False}  # both kinds were checked


def test_the_margins_fall_as_the_dob_cutoff_nears_the_lag_pole():
    """A 0.41 ms lag (its pole at 2440 rad/s): the phase margin falls with the cutoff and
    is below the lag-free loop's at every cutoff."""
    cutoffs = (300.0, 700.0, 1200.0, 1846.0)
    with_lag = [kernel_margins(_cfg(lag=4.1e-4, cutoff=c)).phase_deg for c in cutoffs]
    without = [kernel_margins(_cfg(cutoff=c)).phase_deg for c in cutoffs]
    assert all(a > b for a, b in zip(with_lag, with_lag[1:], strict=False)), with_lag
    assert all(a < b for a, b in zip(with_lag, without, strict=True))
    # lag_s overrides the plant's own lag (0 here): the same margins
    assert kernel_margins(_cfg(cutoff=1846.0), lag_s=4.1e-4).phase_deg == pytest.approx(
        kernel_margins(_cfg(lag=4.1e-4, cutoff=1846.0)).phase_deg, abs=1e-9
    )


def test_the_constraint_picks_its_loop():
    cfg = _cfg(lag=4.1e-4, cutoff=1846.0)
    old = constraint_margins(cfg, None, MarginsSpec())
    new = constraint_margins(cfg, None, MarginsSpec(loop="kernel"))
    free = constraint_margins(cfg, None, MarginsSpec(loop="kernel", lag_s=0.0))
    assert new.phase_deg < free.phase_deg < old.phase_deg
    with pytest.raises(ValueError, match="lag_s: only the loop 'kernel'"):
        MarginsSpec(lag_s=1e-4)


def test_what_the_loop_does_not_model_is_refused():
    plant = {"two_mass": {"measured_mass_kg": 0.1, "stiffness_N_per_m": 1e6}}
    two = ExperimentConfig(duration_s=0.05, plant=plant, controllers=["pi_sfc"],
                           reference={"kind": "constant"})  # fmt: skip
    with pytest.raises(ConfigError, match="a second mass"):
        loop_of(two)
    obs = ExperimentConfig(duration_s=0.05, reference={"kind": "constant"},
                           controllers=[{"preset": "pi_sfc", "observer": {"kind": "riccati"}}])  # fmt: skip
    with pytest.raises(ConfigError, match="the observer of Ch. 6"):
        loop_of(obs, obs.controllers[0])
    force = ExperimentConfig(duration_s=0.05, plant={"position_force_N_per_m_k": [0.0, -1e3]},
                             controllers=["pi_sfc"], reference={"kind": "constant"})  # fmt: skip
    with pytest.raises(ConfigError, match="the position force"):
        loop_of(force)
