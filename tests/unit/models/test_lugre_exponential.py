"""Tests of ``plant.lugre.integrator: exponential`` (extended_plant.strang_hold_ext).

The exact bristle step (:func:`lugre.bristle_exponential`) against the closed form and
Eq. (3); the Strang-split plant against ``scipy.integrate.solve_ivp`` (Radau, rtol 1e-10)
in pre-sliding and in sliding at 25 mm/s with npmdm_fit4's parameters, next to RK4 at its
required substeps; the substep rule; the config key. The pure-Python twin with the option
on is checked in tests/benchmarks/test_bench.py, beside the other machine extensions.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ivp_reference import zoh_solve_ivp  # noqa: I001  (tests/unit/models/ivp_reference.py)
from pydantic import ValidationError
from scipy.integrate import solve_ivp

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models import extended_plant as X
from npmdm_cli.models.friction import SIGN_ATAN, SIGN_EXACT, stribeck_force
from npmdm_cli.models.lugre import (
    bristle_exponential,
    bristle_rate,
    lugre_force,
    steady_state_force,
    stribeck_level,
)
from npmdm_cli.models.parameters import TABLE10
from npmdm_cli.models.plant_setup import pack
from npmdm_cli.study.packing import substeps_for
from npmdm_cli.study.simulation import prepare, run

# npmdm_fit4's committed LuGre and friction values (its overlay is in git: research/calibration-history.md)
S0, S1, S2 = 2941307.328413924, 393.0923651751264, 1.0
FC, FS = 0.0462227339632268, 0.062116235578938014
PLANT = TABLE10.model_copy(
    update={"friction": TABLE10.friction.model_copy(update={"coulomb_N": FC, "static_N": FS})}
)
VS, DL = PLANT.friction.stribeck_velocity_m_per_s, PLANT.friction.shape_factor
GAIN = PLANT.motor_constant_N_per_A * PLANT.resistance_coefficient
TS = 1e-4
PP = pack(PLANT, SIGN_ATAN, 100.0)
PE_RK4 = X.pack_extensions(PLANT, lugre=(S0, S1, S2))
PE_EXP = X.pack_extensions(PLANT, lugre=(S0, S1, S2), lugre_integrator="exponential")
#: The substep rule's speed for a 1 mm, 2 Hz sine: max(2 |r_dot|, 1 mm/s) (models.extended_plant)
V_MAX_2HZ = 2.0 * 2.0 * math.pi * 2.0 * 1e-3


# ---- the exact bristle step -------------------------------------------------------------


@pytest.mark.parametrize("v", [-0.3, -0.025, -1e-4, 1e-6, 1e-3, 0.025, 0.2])
def test_bristle_step_is_the_exact_frozen_velocity_solution(v):
    """z(tau) = z_ss + (z0 - z_ss) exp(-a tau) and solve_ivp (Radau, rtol 1e-12) to 1e-9."""
    g = stribeck_level(v, FC, FS, VS, DL)
    a, z_ss = S0 * abs(v) / g, math.copysign(g, v) / S0
    z0 = -0.7 * z_ss
    for tau in (1e-7, 1e-4, 3.0 / a):
        got = bristle_exponential(v, z0, tau, S0, FC, FS, VS, DL)
        assert got == pytest.approx(z_ss + (z0 - z_ss) * math.exp(-a * tau), rel=1e-13)
        sol = solve_ivp(
            lambda t, z: [bristle_rate(v, z[0], S0, FC, FS, VS, DL)],
            (0.0, tau),
            [z0],
            method="Radau",
            rtol=1e-12,
            atol=1e-22,
        )
        assert got == pytest.approx(sol.y[0, -1], rel=1e-9, abs=1e-9 * abs(z_ss))
    # a semigroup (exact flow): two half steps are one step, to rounding
    half = bristle_exponential(v, bristle_exponential(v, z0, 5e-5, S0, FC, FS, VS, DL), 5e-5,
                               S0, FC, FS, VS, DL)  # fmt: skip
    assert half == pytest.approx(bristle_exponential(v, z0, 1e-4, S0, FC, FS, VS, DL), rel=1e-13)


def test_bristle_step_at_rest_and_bounded():
    """v = 0: dz/dt = 0, z unchanged; any step keeps |z| <= max(|z0|, g / sigma0)."""
    assert bristle_exponential(0.0, 1.3e-8, 1.0, S0, FC, FS, VS, DL) == 1.3e-8
    assert bristle_exponential(-0.0, -2e-9, 1e-4, S0, FC, FS, VS, DL) == -2e-9
    for v in (-0.5, -1e-7, 1e-7, 0.5):
        for tau in (1e-9, 1e-4, 1.0, 1e6):
            z = bristle_exponential(v, -math.copysign(FS / S0, v), tau, S0, FC, FS, VS, DL)
            assert abs(z) <= FS / S0 * (1 + 1e-15)


@pytest.mark.parametrize("v", [-0.3, -1e-2, -1e-4, 1e-5, 1e-3, 0.025, 0.2])
def test_steady_state_is_eq3(v):
    """Constant v: repeated exact steps (any length) settle at z_ss, and the force is Eq. (3)
    with the exact sign, g(v) sign(v) + sigma2 v (rtol 1e-12)."""
    z = 0.0
    for _ in range(400):
        z = bristle_exponential(v, z, TS, S0, FC, FS, VS, DL)
    z = bristle_exponential(v, z, 50.0 * stribeck_level(v, FC, FS, VS, DL) / (S0 * abs(v)),
                            S0, FC, FS, VS, DL)  # fmt: skip
    force = lugre_force(v, z, bristle_rate(v, z, S0, FC, FS, VS, DL), S0, S1, S2)
    eq3 = stribeck_force(v, FC, FS, S2, VS, DL, SIGN_EXACT, 0.0)
    assert force == pytest.approx(eq3, rel=1e-12)
    assert steady_state_force(v, FC, FS, S2, VS, DL) == pytest.approx(force, rel=1e-12)


# ---- the split plant against solve_ivp ----------------------------------------------------


def _reference(u, pe):
    """solve_ivp (Radau, rtol 1e-10, atol 1e-15) of :func:`extended_plant.rates_py`, ZOH."""
    return zoh_solve_ivp(
        lambda y, uk: X.rates_py(y, uk, PP, pe),
        u,
        np.zeros(X.N_EXT_STATE),
        TS,
        "Radau",
        1e-10,
        1e-15,
    )


def _force(states):
    """The LuGre force sigma0 z + sigma1 z' + sigma2 v along a state history."""
    return np.array(
        [lugre_force(s[1], s[2], bristle_rate(s[1], s[2], S0, FC, FS, VS, DL), S0, S1, S2)
         for s in states]
    )  # fmt: skip


def _errors(got, ref):
    """Max error of x, v, z and the force, each relative to the reference's max |.|."""
    cols = [(got[:, c], ref[:, c]) for c in (X.X_POS, X.X_VEL, X.X_Z)]
    cols.append((_force(got), _force(ref)))
    return np.array([np.abs(g - r).max() / np.abs(r).max() for g, r in cols])


def _sliding_input(n):
    """u that moves the stage as x = A (1 - cos w t), 5 Hz, peak speed 25 mm/s: from rest,
    break-away, sliding, a reversal at 0.1 s (the plant's inverse with Eq. 3's friction)."""
    t = (np.arange(n) + 0.5) * TS
    w = 2.0 * math.pi * 5.0
    amp = 0.025 / w
    x, v, a = amp * (1 - np.cos(w * t)), amp * w * np.sin(w * t), amp * w * w * np.cos(w * t)
    fr = np.array([steady_state_force(vi, FC, FS, S2, VS, DL) for vi in v])
    return (
        PLANT.mass_kg * a + PLANT.damping_N_s_per_m * v + PLANT.stiffness_N_per_m * x + fr
    ) / GAIN


def test_presliding_matches_solve_ivp_and_is_a_spring():
    """A 3 mN, 20 Hz force (F_c = 46 mN): pre-sliding, z ~ x, F ~ sigma0 x + (sigma1+sigma2) v.

    Exponential at its 1 substep per 0.1 ms: measured 2.8e-4 / 2.3e-3 / 2.7e-4 / 2.8e-4
    (x, v, z, F; max error relative to the reference's max |.|), falling 4.0x per halving
    of h: Strang's second order (the bristle spring sqrt(sigma0/m) = 1315 1/s is treated
    like position-Verlet, h omega = 0.13). Tolerances 1.5x the measured. RK4 at its 5
    substeps: measured <= 7.7e-8 (the reference's own rtol 1e-10 accumulated over 500
    samples), tolerance 3e-7. The spring: z - x and F - (sigma0 x + (sigma1 + sigma2) v)
    are of order sigma0 |x| / g (measured 4.9 %, sigma0 |z| = 0.067 F_c).
    """
    u = 0.003 * np.sin(2.0 * math.pi * 20.0 * (np.arange(500) + 0.5) * TS) / GAIN
    ref = _reference(u, PE_RK4)
    n_rk4 = X.required_substeps_ext(PP, PE_RK4, TS, 1e-3)
    assert X.required_substeps_ext(PP, PE_EXP, TS, 1e-3) == 1
    assert np.all(_errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_RK4, TS, n_rk4), ref) < 3e-7)
    e1 = _errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_EXP, TS, 1), ref)
    e2 = _errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_EXP, TS, 2), ref)
    assert np.all(e1 < 1.5 * np.array([2.8e-4, 2.3e-3, 2.7e-4, 2.8e-4])), e1
    assert np.all(e1 / e2 > 3.5), e1 / e2  # second order
    x, v, z = ref[:, X.X_POS], ref[:, X.X_VEL], ref[:, X.X_Z]
    assert np.abs(S0 * z).max() < 0.1 * FC  # below break-away
    assert np.abs(z - x).max() < 0.1 * np.abs(x).max()
    spring = S0 * x + (S1 + S2) * v
    assert np.abs(_force(ref) - spring).max() < 0.1 * np.abs(spring).max()


def test_sliding_at_25_mm_s_matches_solve_ivp():
    """From rest to 25 mm/s and through a reversal, npmdm_fit4's sigma0/F_c/F_s (a = 1.3e6 1/s).

    Exponential at 1 substep (RK4 needs 229 at this speed): measured x 1.1e-4, v 2.1e-4,
    z 3.8e-2, F 4.4e-2 relative to their max |.|; tolerances 1.5x that. The bristle error
    sits at the break-away and the reversal, where ``z`` swings by 2 g / sigma0 = 40 nm in a
    few samples (the stage moves ~v_dot h^2 = 8 nm per sample there) and the frozen-``v``
    half steps do not resolve it: the error falls ~2.4x per halving of h there (order
    reduction in the stiff regime), 1.1e-3 in F at 16 substeps. In steady sliding ``z``
    sits on ``z_ss(v)`` and the scheme is accurate. RK4 at its substeps: x, v < 1e-9,
    z, F < 1e-5 (measured 2.9e-7, 2.4e-6).
    """
    u = _sliding_input(1200)
    ref = _reference(u, PE_RK4)
    assert np.abs(ref[:, X.X_VEL]).max() == pytest.approx(0.025, rel=0.01)
    n_rk4 = X.required_substeps_ext(PP, PE_RK4, TS, 0.05)
    assert n_rk4 > 200 and X.required_substeps_ext(PP, PE_EXP, TS, 0.05) == 1
    e_rk4 = _errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_RK4, TS, n_rk4), ref)
    assert np.all(e_rk4 < np.array([1e-9, 1e-9, 1e-5, 1e-5])), e_rk4
    e1 = _errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_EXP, TS, 1), ref)
    assert np.all(e1 < 1.5 * np.array([1.1e-4, 2.1e-4, 3.8e-2, 4.4e-2])), e1
    e16 = _errors(X.simulate_open_loop_ext(ref[0], u, PP, PE_EXP, TS, 16), ref)
    assert np.all(e16 < e1 / 8.0), e16


# ---- substeps, config ----------------------------------------------------------------


def test_substeps_leave_the_bristle_rate_out():
    """1 mm, 2 Hz sine, fit4's values: RK4 115 substeps (sigma0 v_max / F_c = 1.6e6 1/s),
    exponential 1 (the pre-sliding spring sqrt(sigma0 / m) = 1315 1/s)."""
    assert X.required_substeps_ext(PP, PE_RK4, TS, V_MAX_2HZ) == 115
    assert X.required_substeps_ext(PP, PE_EXP, TS, V_MAX_2HZ) == 1
    lam = X.stiffness_eigenvalue_ext(PP, PE_EXP, V_MAX_2HZ)
    assert lam == pytest.approx(math.sqrt(S0 / PLANT.mass_kg), rel=1e-3)
    assert lam == X.stiffness_eigenvalue_ext(PP, PE_EXP, 10.0)  # no speed dependence
    stiff = X.pack_extensions(PLANT, lugre=(1e6, 1e5, S2), lugre_integrator="exponential")
    assert X.stiffness_eigenvalue_ext(PP, stiff, V_MAX_2HZ) >= (2e5 + S2) / PLANT.mass_kg


def _cfg(lugre=None, friction_model="lugre", **extra):
    plant = {"friction_model": friction_model, "friction": {"coulomb_N": FC, "static_N": FS}}
    plant["lugre"] = {"sigma0_N_per_m": S0, "sigma1_N_s_per_m": S1, **(lugre or {})}
    return ExperimentConfig(
        duration_s=0.02,
        plant={"parameters": "table10", **plant},
        sensor={"noise_std_m": 1e-9},
        dob={"kind": "classical"},
        controllers=["pi_sfc", "dfmrac"],
        reference={"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 2.0},
        **extra,
    )


def test_config_key_and_defaults():
    """integrator: rk4 is the default (same pe, same substeps); exponential packs code 2 and
    needs 1 substep; with friction_model: stribeck the key is ignored (like the other lugre
    keys): not extended, and the run is bit-identical to the one without it."""
    default, rk4, exp = _cfg(), _cfg({"integrator": "rk4"}), _cfg({"integrator": "exponential"})
    assert default.plant.lugre.integrator == "rk4"
    assert (substeps_for(default), substeps_for(rk4), substeps_for(exp)) == (115, 115, 1)
    ctrl = default.controllers[0]
    pe = [prepare(c, ctrl, 1).kernel.plant.pe for c in (default, rk4, exp)]
    assert np.array_equal(pe[0], pe[1]) and pe[0][X.E_LUGRE] == X.LUGRE_RK4
    assert pe[2][X.E_LUGRE] == X.LUGRE_EXPONENTIAL
    plain = _cfg(friction_model="stribeck")
    ignored = _cfg({"integrator": "exponential"}, friction_model="stribeck")
    assert not ignored.plant.extended
    a, b = run(prepare(plain, ctrl, 1)), run(prepare(ignored, ctrl, 1))
    assert np.array_equal(a.e, b.e) and np.array_equal(a.w_final, b.w_final)
    with pytest.raises(ValidationError, match="integrator"):
        _cfg({"integrator": "euler"})


def test_rk4_code_path_is_the_old_step():
    """hold_ext with integrator rk4 is rk4_hold_ext, bit for bit (the default is untouched)."""
    rng = np.random.default_rng(3)
    u = rng.uniform(-0.1, 0.1, 300)
    got = X.simulate_open_loop_ext(np.zeros(X.N_EXT_STATE), u, PP, PE_RK4, TS, 7)
    s = np.zeros(X.N_EXT_STATE)
    for k, uk in enumerate(u):
        X.rk4_hold_ext(s, uk, PP, PE_RK4, TS, 7)
        assert np.array_equal(s, got[k + 1])
