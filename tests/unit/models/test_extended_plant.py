"""Tests of the machine extensions of the plant (npmdm_cli.models.extended_plant and parts).

References: an independent pure-Python right-hand side written from the equations in the
module docstrings, integrated by ``scipy.integrate.solve_ivp`` with the input held over
each sample; the plant of Eq. (1)-(3) (``plant.simulate_open_loop``) where an extension is
equivalent to a parameter change; the step response ``1 - exp(-t/tau)`` of the lag; the
mode frequency ``sqrt(k12 (1/m1 + 1/m2)) / 2 pi``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ivp_reference import zoh_solve_ivp  # noqa: I001  (tests/unit/models/ivp_reference.py)

from npmdm_cli.models import extended_plant as X
from npmdm_cli.models.friction import SIGN_ATAN
from npmdm_cli.models.parameters import TABLE10, StribeckFriction
from npmdm_cli.models.plant import simulate_open_loop
from npmdm_cli.models.plant_setup import pack
from npmdm_cli.models.position_force import polynomial_force
from npmdm_cli.models.structure import mode_frequency_hz

TS = 1e-4
K_ATG = 100.0
G = TABLE10.motor_constant_N_per_A * TABLE10.resistance_coefficient
M, C, D = TABLE10.mass_kg, TABLE10.stiffness_N_per_m, TABLE10.damping_N_s_per_m
FR = TABLE10.friction


def _eq3(v):
    """Eq. (3) with the atan sign of Section 1.4.2."""
    sg = 2.0 / math.pi * math.atan(K_ATG * v)
    shape = math.exp(-(abs(v / FR.stribeck_velocity_m_per_s) ** FR.shape_factor))
    return (FR.coulomb_N + (FR.static_N - FR.coulomb_N) * shape) * sg + FR.viscous_N_s_per_m * v


def _reference_rhs(s, u, tau, gain, two_mass, coeffs):
    """The module docstring's equations written out, independent of the code under test."""
    x1, v1, _z, cur, x2, v2 = s
    drive = cur if tau > 0 else u
    dcur = (u - cur) / tau if tau > 0 else 0.0
    fx = sum(a * x1**k for k, a in enumerate(coeffs))
    f = gain * G * drive - C * x1 - D * v1 - _eq3(v1) + fx
    if two_mass is None:
        return [v1, f / M, 0.0, dcur, 0.0, 0.0]
    m2, k12, d12 = two_mass
    f12 = k12 * (x1 - x2) + d12 * (v1 - v2)
    return [v1, (f - f12) / (M - m2), 0.0, dcur, v2, f12 / m2]


def _solve_ivp_held(u, s0, **opt):
    return zoh_solve_ivp(
        lambda y, uk: _reference_rhs(y, uk, **opt), u, s0, TS, "DOP853", 1e-12, 1e-18
    )


CASES = {
    "lag": dict(tau=1e-3, gain=1.0, two_mass=None, coeffs=()),
    "gain": dict(tau=0.0, gain=0.8, two_mass=None, coeffs=()),
    "poly": dict(tau=0.0, gain=1.0, two_mass=None, coeffs=(0.05, -3000.0, 2.0e5, -1.0e8)),
    "two_mass": dict(tau=0.0, gain=1.0, two_mass=(0.4, 2.0e5, 20.0), coeffs=()),
    "all": dict(tau=5e-4, gain=1.1, two_mass=(0.4, 2.0e5, 20.0), coeffs=(0.05, -3000.0)),
}


@pytest.mark.parametrize("case", list(CASES))
def test_extended_plant_matches_solve_ivp(case):
    """0.1 s of held random inputs: RK4 at the module's substeps vs DOP853 (rtol 1e-12).

    Agreement within 1e-5 of each state's range. Measured (first 40 samples): 2e-7 ... 4e-7
    in v1 (Eq. 3's ``|v/v_s|^delta`` has an infinite slope at v = 0, so RK4 is second
    order at reversals, as for the thesis plant), 5.9e-6 in the lag state at
    ``Ts / tau_a = 0.2`` (RK4's local error ``(h lambda)^5 / 120``).
    """
    opt = CASES[case]
    pe = X.pack_extensions(
        TABLE10,
        actuator_tau_s=opt["tau"],
        actuator_gain=opt["gain"],
        two_mass=opt["two_mass"],
        position_coeffs=opt["coeffs"],
    )
    pp = pack(TABLE10, SIGN_ATAN, K_ATG)
    u = np.repeat(np.random.default_rng(3).uniform(-0.4, 0.75, 50), 20)
    s0 = [1e-4, 0.0, 0.0, 0.0, 1e-4, 0.0]
    n_sub = X.required_substeps_ext(pp, pe, TS, 0.05)
    got = X.simulate_open_loop_ext(np.array(s0), u, pp, pe, TS, n_sub)
    ref = _solve_ivp_held(u, s0, **opt)
    for col in range(X.N_EXT_STATE):
        scale = np.abs(ref[:, col]).max()
        if scale == 0.0:
            assert np.all(got[:, col] == 0.0)
            continue
        assert np.max(np.abs(got[:, col] - ref[:, col])) < 1e-5 * scale, col


def test_extensions_off_is_the_thesis_plant():
    """Every extension off: the extended RK4 gives plant.rk4_hold's states bit for bit."""
    pp = pack(TABLE10, SIGN_ATAN, K_ATG)
    pe = X.pack_extensions(TABLE10)
    u = np.random.default_rng(4).uniform(-0.4, 0.75, 500)
    a = X.simulate_open_loop_ext(np.array([1e-4, 0, 0, 0, 0, 0.0]), u, pp, pe, TS, 2)
    b = simulate_open_loop(np.array([1e-4, 0.0]), u, pp, TS, 2)
    assert np.array_equal(a[:, :2], b)
    assert np.all(a[:, 2:] == 0.0)


def test_linear_position_force_is_a_stiffness_change():
    """F_x = -k_c x equals the plant with stiffness c + k_c (rtol 1e-10)."""
    kc = 3000.0
    pp = pack(TABLE10, SIGN_ATAN, K_ATG)
    pe = X.pack_extensions(TABLE10, position_coeffs=(0.0, -kc))
    stiff = TABLE10.model_copy(update={"stiffness_N_per_m": C + kc})
    u = np.random.default_rng(5).uniform(-0.4, 0.75, 500)
    a = X.simulate_open_loop_ext(np.array([1e-4, 0, 0, 0, 0, 0.0]), u, pp, pe, TS, 1)
    b = simulate_open_loop(np.array([1e-4, 0.0]), u, pack(stiff, SIGN_ATAN, K_ATG), TS, 1)
    for col in range(2):
        scale = np.abs(b[:, col]).max()
        np.testing.assert_allclose(a[:, col], b[:, col], rtol=1e-10, atol=1e-10 * scale)


def test_polynomial_force_is_horner():
    coeffs = np.array([0.0, 0.0, 1.5, -2.0, 4.0, 0.5, 0.25, 0.0])
    for x in (-0.01, 0.0, 3e-3, 0.7):
        want = 1.5 - 2.0 * x + 4.0 * x**2 + 0.5 * x**3 + 0.25 * x**4
        assert polynomial_force(x, coeffs, 2, 5) == pytest.approx(want, rel=1e-14, abs=1e-300)
    assert polynomial_force(0.3, coeffs, 2, 0) == 0.0


def test_actuator_lag_step_response():
    """Lag only, frictionless: i = u (1 - exp(-t/tau)) at every sample, to 2e-8 (of u = 0.5).

    RK4's local error at ``Ts / tau = 0.05`` is ``0.05^5 / 120 = 2.6e-9`` relative; measured
    1.0e-8 absolute after 200 samples, and 16x less with 2 substeps (4th order).
    """
    tau = 2e-3
    plant = TABLE10.model_copy(
        update={"friction": StribeckFriction(), "stiffness_N_per_m": 1e-9, "damping_N_s_per_m": 0}
    )
    pp = pack(plant, SIGN_ATAN, K_ATG)
    pe = X.pack_extensions(plant, actuator_tau_s=tau)
    s = X.simulate_open_loop_ext(np.zeros(6), np.full(200, 0.5), pp, pe, TS, 1)
    t = np.arange(201) * TS
    want = 0.5 * (1.0 - np.exp(-t / tau))
    err1 = np.max(np.abs(s[:, X.X_I] - want))
    assert err1 < 2e-8
    s2 = X.simulate_open_loop_ext(np.zeros(6), np.full(200, 0.5), pp, pe, TS, 2)
    assert 12.0 < err1 / np.max(np.abs(s2[:, X.X_I] - want)) < 20.0


def test_two_mass_mode_frequency():
    """Free vibration of x1 - x2 (frictionless, no c, d): the mode of structure.py (0.5 %)."""
    m2, k12 = 0.5, 4.0e6
    plant = TABLE10.model_copy(
        update={"friction": StribeckFriction(), "stiffness_N_per_m": 1e-9, "damping_N_s_per_m": 0}
    )
    pp = pack(plant, SIGN_ATAN, K_ATG)
    pe = X.pack_extensions(plant, two_mass=(m2, k12, 0.0))
    s0 = np.array([1e-6, 0, 0, 0, 0, 0.0])
    s = X.simulate_open_loop_ext(s0, np.zeros(4000), pp, pe, TS, 4)
    rel = s[:, X.X_POS] - s[:, X.X_POS2]
    crossings = np.flatnonzero(np.diff(np.sign(rel)) != 0)
    f_meas = (len(crossings) - 1) / 2.0 / ((crossings[-1] - crossings[0]) * TS)
    assert f_meas == pytest.approx(mode_frequency_hz(M - m2, m2, k12), rel=5e-3)


def test_substep_rule_follows_the_stiffest_extension():
    """tau_a = 1e-6 s needs Ts/tau / 1.39 = 72 substeps; 2 kHz mode: ceil(Ts w / 1.39)."""
    pp = pack(TABLE10, SIGN_ATAN, K_ATG)
    assert X.required_substeps_ext(pp, X.pack_extensions(TABLE10), TS, 0.01) == 1
    lag = X.pack_extensions(TABLE10, actuator_tau_s=1e-6)
    assert X.required_substeps_ext(pp, lag, TS, 0.01) == math.ceil(100.0 / (0.5 * 2.785))
    m2 = 0.4
    k12 = (2 * math.pi * 2000.0) ** 2 / (1 / (M - m2) + 1 / m2)
    mode = X.pack_extensions(TABLE10, two_mass=(m2, k12, 0.0))
    want = math.ceil(TS * 2 * math.pi * 2000.0 / (0.5 * 2.785))
    assert X.required_substeps_ext(pp, mode, TS, 0.01) == want


def test_pack_refuses_bad_values():
    with pytest.raises(ValueError, match="m2"):
        X.pack_extensions(TABLE10, two_mass=(TABLE10.mass_kg, 1e5, 0.0))
    with pytest.raises(ValueError, match="coefficients"):
        X.pack_extensions(TABLE10, position_coeffs=(0.0,) * 7)
