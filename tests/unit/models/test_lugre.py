"""Tests of npmdm_cli.models.lugre (Canudas de Wit et al., IEEE TAC 40(3), 1995) on Eq. (3).

References: the steady state against Eq. (3) with the exact sign (the plant's own
:func:`friction.stribeck_force`); the bristle ODE at an imposed velocity integrated by
``scipy.integrate.solve_ivp``; the pre-sliding spring against ``sigma0 x``; the static
deflection of the plant under a small force against ``F / (c + sigma0)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ivp_reference import zoh_solve_ivp  # noqa: I001  (tests/unit/models/ivp_reference.py)
from scipy.integrate import solve_ivp

from npmdm_cli.models import extended_plant as X
from npmdm_cli.models.friction import SIGN_ATAN, SIGN_EXACT, stribeck_force
from npmdm_cli.models.lugre import (
    bristle_rate,
    lugre_force,
    steady_state_force,
    stiffness_rate,
    stribeck_level,
)
from npmdm_cli.models.parameters import TABLE10
from npmdm_cli.models.plant_setup import pack

FR = TABLE10.friction
FC, FS, SIG, VS, DL = (
    FR.coulomb_N,
    FR.static_N,
    FR.viscous_N_s_per_m,
    FR.stribeck_velocity_m_per_s,
    FR.shape_factor,
)
S0, S1 = 2.0e6, 1.0e3  # FINDINGS §7: sigma0 = 2e6 N/m, sigma1 ~ 2 zeta sqrt(sigma0 m)


def _g(v):
    """g(v) of Eq. (3) written out: F_c + (F_s - F_c) exp(-|v/v_s|^delta)."""
    return FC + (FS - FC) * math.exp(-(abs(v / VS) ** DL))


def _z_ode(t, z, v_of_t):
    v = v_of_t(t)
    return [v - S0 * abs(v) * z[0] / _g(v)]


@pytest.mark.parametrize("v", [-0.3, -1e-2, -1e-4, 1e-5, 1e-3, 0.05, 0.2])
def test_steady_state_equals_eq3(v):
    """Constant v: F(t) -> g(v) sign(v) + sigma2 v = Eq. (3) with the exact sign (rtol 1e-9).

    The bristle ODE is integrated by solve_ivp (Radau, rtol 1e-12) for 30 time constants
    ``g / (sigma0 |v|)``; the force is then read with the module's own functions.
    """
    t_end = 30.0 * _g(v) / (S0 * abs(v))
    sol = solve_ivp(
        _z_ode, (0.0, t_end), [0.0], args=(lambda t: v,), method="Radau", rtol=1e-12, atol=1e-18
    )
    z = sol.y[0, -1]
    zd = bristle_rate(v, z, S0, FC, FS, VS, DL)
    got = lugre_force(v, z, zd, S0, S1, SIG)
    eq3 = stribeck_force(v, FC, FS, SIG, VS, DL, SIGN_EXACT, 0.0)
    assert got == pytest.approx(eq3, rel=1e-9)
    assert steady_state_force(v, FC, FS, SIG, VS, DL) == pytest.approx(eq3, rel=1e-14)
    assert z == pytest.approx(math.copysign(_g(v), v) / S0, rel=1e-9)  # z_ss = g sign(v)/sigma0


def test_stribeck_level_is_eq3_magnitude():
    """g(v) equals |Eq. (3)| without the viscous term, for any v (rtol 1e-14)."""
    for v in (-0.5, -1e-3, 0.0, 1e-6, 0.2):
        assert stribeck_level(v, FC, FS, VS, DL) == pytest.approx(_g(v), rel=1e-14)


@pytest.mark.parametrize("amp", [1e-10, 1e-9, 1e-8])
def test_presliding_force_is_a_spring(amp):
    """|x| << F_c/sigma0 = 1.25 µm: F ~ sigma0 x + (sigma1 + sigma2) v, to 2 amp sigma0/F_c.

    The motion ``x = amp sin(2 pi t)`` is imposed kinematically and ``z`` integrated by
    solve_ivp from z = 0 at x = 0. The deviation from the linear spring-damper is of order
    ``sigma0 |x| / g`` (measured 0.5-0.9 of this bound); at 10 nm that is 1.6 %.
    """
    w = 2.0 * math.pi

    def vel(t):
        return amp * w * math.cos(w * t)

    ts = np.linspace(0.0, 1.0, 401)
    sol = solve_ivp(
        _z_ode, (0.0, 1.0), [0.0], args=(vel,), method="LSODA", t_eval=ts, rtol=1e-11, atol=1e-20
    )
    f = np.array(
        [
            lugre_force(vel(t), z, bristle_rate(vel(t), z, S0, FC, FS, VS, DL), S0, S1, SIG)
            for t, z in zip(ts, sol.y[0], strict=True)
        ]
    )
    spring = S0 * amp * np.sin(w * ts) + (S1 + SIG) * np.array([vel(t) for t in ts])
    scale = S0 * amp
    bound = 2.0 * S0 * amp / FC
    assert np.max(np.abs(f - spring)) / scale < bound
    assert np.max(np.abs(f)) == pytest.approx(
        scale * math.hypot(1.0, (S1 + SIG) * w / S0), rel=bound
    )


def test_plant_static_deflection_is_presliding_stiffness():
    """A held force F << F_c on the LuGre plant settles at x = F / (c + sigma0) (rtol 0.5 %).

    Table-10 plant, sigma1 = 2 sqrt(sigma0 m) (critically damped bristle mode), no external
    force: ``k_m k_r u = 0.01 N``; after 0.2 s the RK4 plant rests at the spring balance
    (the z equation deviates from ``z' = x'`` by sigma0 z / g = F / g = 0.4 %).
    """
    s1 = 2.0 * math.sqrt(S0 * TABLE10.mass_kg)
    pp = pack(TABLE10, SIGN_ATAN, 100.0)
    pe = X.pack_extensions(TABLE10, lugre=(S0, s1, SIG))
    g = TABLE10.motor_constant_N_per_A * TABLE10.resistance_coefficient
    force = 0.01
    u = np.full(2000, force / g)
    n_sub = X.required_substeps_ext(pp, pe, 1e-4, 1e-3)
    s = X.simulate_open_loop_ext(np.zeros(X.N_EXT_STATE), u, pp, pe, 1e-4, n_sub)
    x_end = s[-1, X.X_POS]
    assert x_end == pytest.approx(force / (TABLE10.stiffness_N_per_m + S0), rel=5e-3)
    assert abs(s[-1, X.X_VEL]) < 1e-9


def test_lugre_plant_matches_solve_ivp():
    """RK4 (the kernel's plant step) against solve_ivp (Radau, rtol 1e-11) on held inputs.

    0.05 s of a random input sequence that crosses from pre-sliding into sliding
    (|u| up to 0.75, force up to 6.75 N > F_s). The |v| in the bristle equation has a kink
    at every velocity reversal, where RK4 drops to low order: the error (relative to each
    state's range) is measured 4.6e-6 / 5e-5 / 6e-5 (x, v, z) at the module's 3 substeps
    and 1.2e-7 / 8.6e-7 / 1.1e-6 at 16; it falls with the substeps, not as h^4.
    """
    pp = pack(TABLE10, SIGN_ATAN, 100.0)
    pe = X.pack_extensions(TABLE10, lugre=(S0, 3.0e3, SIG))
    rng = np.random.default_rng(7)
    u = np.repeat(rng.uniform(-0.4, 0.75, 25), 20)
    n_sub = X.required_substeps_ext(pp, pe, 1e-4, 0.05)
    assert n_sub == 3
    ref = _solve_ivp_reference(u, pp, pe)
    for substeps, tol in ((n_sub, (1e-5, 1e-4, 1e-4)), (16, (2e-7, 2e-6, 2e-6))):
        got = X.simulate_open_loop_ext(np.zeros(X.N_EXT_STATE), u, pp, pe, 1e-4, substeps)
        assert np.abs(got[:, X.X_VEL]).max() > 1e-3  # it slid
        for col, t in zip((X.X_POS, X.X_VEL, X.X_Z), tol, strict=True):
            err = np.max(np.abs(got[:, col] - ref[:, col])) / np.abs(ref[:, col]).max()
            assert err < t, (substeps, col, err)


def _solve_ivp_reference(u, pp, pe, dt=1e-4):
    """Integrate :func:`extended_plant.rates_py` sample by sample with ``u`` held (ZOH)."""
    return zoh_solve_ivp(
        lambda y, uk: X.rates_py(y, uk, pp, pe),
        u,
        np.zeros(X.N_EXT_STATE),
        dt,
        "Radau",
        1e-11,
        1e-16,
    )


def test_stiffness_rate_bounds_sliding_and_presliding():
    """sigma0 v / min(F_c, F_s) while sliding; sqrt(sigma0/m) or (sigma1+sigma2)/m at rest."""
    assert stiffness_rate(S0, 0.0, 0.0, 1.7, FC, FS, 0.01) == pytest.approx(S0 * 0.01 / FC)
    assert stiffness_rate(S0, 0.0, 0.0, 1.7, FC, FS, 0.0) == pytest.approx(math.sqrt(S0 / 1.7))
    assert stiffness_rate(S0, 1e5, 0.0, 1.7, FC, FS, 0.0) == pytest.approx(1e5 / 1.7)
