"""The plant of Eq. (1)-(3) with the machine extensions: LuGre, actuator lag, F_x(x), two masses.

Extended state ``s = [x1, v1, z, i, x2, v2]``: the actuated body's position and velocity,
the LuGre bristle deflection ``z`` (:mod:`npmdm_cli.models.lugre`), the amplifier output
``i`` (:mod:`npmdm_cli.models.actuator`) and the measured body's position and velocity
(:mod:`npmdm_cli.models.structure`). The rates are::

    i'  = (u - i) / tau_a                                   (0 without the lag)
    z'  = v1 - sigma0 |v1| z / g(v1)                        (0 with Stribeck friction)
    F_r = sigma0 z + sigma1 z' + sigma2 v1     (LuGre)  or  Eq. (3) (Stribeck, as plant.py)
    F   = lambda_a k_m k_r i - c x1 - d v1 + F_ext - F_r + F_x(x1)
    two masses:  m1 v1' = F - F_12,  m2 v2' = F_12,  F_12 = k12 (x1 - x2) + d12 (v1 - v2)
    one mass:    m  v1' = F,          x2' = v2' = 0 (unused; the sensor reads x1)

The input ``u`` is held over each sample (ZOH) and the state is integrated with classic RK4
in ``substeps`` equal steps, the same scheme as :func:`npmdm_cli.models.plant.rk4_hold`.
With every extension off the kernel keeps calling ``plant.rk4_hold`` (bit-identical
results); this module is only used when one is on. :func:`hold_ext` is the kernel's step:
:func:`rk4_hold_ext`, or with ``plant.lugre.integrator: exponential``
:func:`strang_hold_ext`, a Strang splitting that takes the LuGre bristle's stiff
relaxation out of RK4 (its docstring gives the scheme, its order and the reasons).

The extension parameters travel in a float vector (layout ``E_*``) next to the plant's
``pp`` (layout ``plant_setup.P_*``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from npmdm_cli.models.actuator import amplifier_output, amplifier_rate, lag_rate
from npmdm_cli.models.friction import friction_slope_at_zero, stribeck_force
from npmdm_cli.models.lugre import (
    bristle_exponential,
    bristle_rate,
    lugre_force,
    stiffness_rate,
)
from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant_setup import (
    P_DAMP,
    P_DELTA,
    P_FC,
    P_FORCE,
    P_FS,
    P_KATG,
    P_KM,
    P_KR,
    P_SIGMA,
    P_SIGN,
    P_STIFF,
    P_VS,
    RK4_STABLE_H_LAMBDA,
    SUBSTEP_SAFETY,
    pack,
)
from npmdm_cli.models.position_force import MAX_DEGREE, polynomial_force
from npmdm_cli.models.structure import coupling_force
from npmdm_cli.util.jit import compile_kernel_functions

compile_kernel_functions()  # Eq. (3)'s friction and the extension functions are kernel functions

#: Extended state layout.
X_POS, X_VEL, X_Z, X_I, X_POS2, X_VEL2 = range(6)
N_EXT_STATE = 6

#: Layout of the extension parameter vector ``pe``.
(
    E_LUGRE,  # LUGRE_RK4 / LUGRE_EXPONENTIAL: LuGre friction, 0.0: Eq. (3)
    E_S0,  # sigma0 (N/m)
    E_S1,  # sigma1 (N s/m)
    E_S2,  # sigma2 (N s/m)
    E_ACT_TAU,  # tau_a (s), 0 = no lag
    E_ACT_GAIN,  # lambda_a, 1 = no gain error
    E_TWO_MASS,  # 1.0: two masses, measured x2
    E_M1,  # m1 (kg) = m - m2
    E_M2,  # m2 (kg)
    E_K12,  # k12 (N/m)
    E_D12,  # d12 (N s/m)
    E_POLY_N,  # number of polynomial coefficients used (0 = no F_x)
    E_POLY0,  # a_0 ... a_MAX_DEGREE (N/m^k)
) = range(13)
N_EXT_PARAMS = E_POLY0 + MAX_DEGREE + 1

#: ``pe[E_LUGRE]``: LuGre with every state in RK4, or with the exponential bristle update
#: (:func:`strang_hold_ext`). Both are > 0.5, the test for "LuGre friction" in :func:`rates`.
LUGRE_RK4 = 1.0
LUGRE_EXPONENTIAL = 2.0
#: The integrators of ``plant.lugre.integrator`` and their codes.
LUGRE_INTEGRATORS = {"rk4": LUGRE_RK4, "exponential": LUGRE_EXPONENTIAL}


def pack_extensions(
    plant: PlantParameters,
    *,
    lugre: tuple[float, float, float] | None = None,
    lugre_integrator: str = "rk4",
    actuator_tau_s: float = 0.0,
    actuator_gain: float = 1.0,
    two_mass: tuple[float, float, float] | None = None,
    position_coeffs: tuple[float, ...] = (),
) -> np.ndarray:
    """The extension vector ``pe`` (layout ``E_*``).

    ``lugre = (sigma0, sigma1, sigma2)``; ``lugre_integrator``: ``"rk4"`` or
    ``"exponential"`` (:data:`LUGRE_INTEGRATORS`; ignored without ``lugre``);
    ``two_mass = (m2, k12, d12)`` with ``m1 = plant.mass_kg - m2``;
    ``position_coeffs = (a_0, a_1, ...)`` in N/m^k.
    """
    if len(position_coeffs) > MAX_DEGREE + 1:
        raise ValueError(f"position force: at most {MAX_DEGREE + 1} coefficients")
    if lugre_integrator not in LUGRE_INTEGRATORS:
        raise ValueError(f"lugre integrator {lugre_integrator!r}: one of {list(LUGRE_INTEGRATORS)}")
    pe = np.zeros(N_EXT_PARAMS)
    if lugre is not None:
        pe[E_LUGRE] = LUGRE_INTEGRATORS[lugre_integrator]
        pe[E_S0], pe[E_S1], pe[E_S2] = lugre
    pe[E_ACT_TAU] = actuator_tau_s
    pe[E_ACT_GAIN] = actuator_gain
    pe[E_M1] = plant.mass_kg
    if two_mass is not None:
        m2, k12, d12 = two_mass
        if not 0.0 < m2 < plant.mass_kg:
            raise ValueError(f"two-mass: m2 = {m2} kg must lie in (0, {plant.mass_kg})")
        pe[E_TWO_MASS] = 1.0
        pe[E_M1] = plant.mass_kg - m2
        pe[E_M2], pe[E_K12], pe[E_D12] = m2, k12, d12
    pe[E_POLY_N] = float(len(position_coeffs))
    for k, a in enumerate(position_coeffs):
        pe[E_POLY0 + k] = a
    return pe


@njit(cache=True)
def rates(x1, v1, z, cur, x2, v2, u, pp, pe):
    """The six state rates ``(x1', v1', z', i', x2', v2')`` of the module docstring."""
    tau = pe[E_ACT_TAU]
    dcur = amplifier_rate(cur, u, tau)
    drive = amplifier_output(cur, u, tau)
    f = pp[P_KM] * pp[P_KR] * pe[E_ACT_GAIN] * drive - pp[P_STIFF] * x1 - pp[P_DAMP] * v1
    f += pp[P_FORCE]
    if pe[E_LUGRE] > 0.5:
        dz = bristle_rate(v1, z, pe[E_S0], pp[P_FC], pp[P_FS], pp[P_VS], pp[P_DELTA])
        f -= lugre_force(v1, z, dz, pe[E_S0], pe[E_S1], pe[E_S2])
    else:
        dz = 0.0
        f -= stribeck_force(
            v1, pp[P_FC], pp[P_FS], pp[P_SIGMA], pp[P_VS], pp[P_DELTA], int(pp[P_SIGN]), pp[P_KATG]
        )
    n_poly = int(pe[E_POLY_N])
    if n_poly > 0:
        f += polynomial_force(x1, pe, E_POLY0, n_poly)
    if pe[E_TWO_MASS] > 0.5:
        f12 = coupling_force(x1, v1, x2, v2, pe[E_K12], pe[E_D12])
        return v1, (f - f12) / pe[E_M1], dz, dcur, v2, f12 / pe[E_M2]
    return v1, f / pe[E_M1], dz, dcur, 0.0, 0.0


@njit(cache=True)
def rk4_hold_ext(s, u, pp, pe, dt, substeps):
    """Advance the extended state ``s`` (6,) in place over ``dt`` with ``u`` held (RK4)."""
    h = dt / substeps
    hh = 0.5 * h
    s0, s1, s2, s3, s4, s5 = s[0], s[1], s[2], s[3], s[4], s[5]
    for _ in range(substeps):
        a0, a1, a2, a3, a4, a5 = rates(s0, s1, s2, s3, s4, s5, u, pp, pe)
        b0, b1, b2, b3, b4, b5 = rates(
            s0 + hh * a0,
            s1 + hh * a1,
            s2 + hh * a2,
            s3 + hh * a3,
            s4 + hh * a4,
            s5 + hh * a5,
            u,
            pp,
            pe,
        )
        c0, c1, c2, c3, c4, c5 = rates(
            s0 + hh * b0,
            s1 + hh * b1,
            s2 + hh * b2,
            s3 + hh * b3,
            s4 + hh * b4,
            s5 + hh * b5,
            u,
            pp,
            pe,
        )
        d0, d1, d2, d3, d4, d5 = rates(
            s0 + h * c0,
            s1 + h * c1,
            s2 + h * c2,
            s3 + h * c3,
            s4 + h * c4,
            s5 + h * c5,
            u,
            pp,
            pe,
        )
        s0 += h / 6.0 * (a0 + 2.0 * b0 + 2.0 * c0 + d0)
        s1 += h / 6.0 * (a1 + 2.0 * b1 + 2.0 * c1 + d1)
        s2 += h / 6.0 * (a2 + 2.0 * b2 + 2.0 * c2 + d2)
        s3 += h / 6.0 * (a3 + 2.0 * b3 + 2.0 * c3 + d3)
        s4 += h / 6.0 * (a4 + 2.0 * b4 + 2.0 * c4 + d4)
        s5 += h / 6.0 * (a5 + 2.0 * b5 + 2.0 * c5 + d5)
    s[0], s[1], s[2], s[3], s[4], s[5] = s0, s1, s2, s3, s4, s5


@njit(cache=True)
def strang_hold_ext(s, u, pp, pe, dt, substeps):
    """Advance ``s`` (6,) in place over ``dt`` with ``u`` held: exponential ``z``, RK4 for the rest.

    The rates of the module docstring are split into ``f = f_A + f_B``: ``f_A`` is the
    bristle equation alone (``z' = v1 - sigma0 |v1| z / g(v1)``, every other rate 0) and
    ``f_B`` everything else at a frozen ``z`` (``x1', v1', i', x2', v2'`` with the LuGre
    force ``sigma0 z + sigma1 z'(v1, z) + sigma2 v1``, ``z' = 0``). Each substep ``h`` is
    Strang's symmetric composition (Strang 1968; Hairer, Lubich and Wanner, *Geometric
    Numerical Integration*, 2nd ed., Springer 2006, §II.5, Eq. 5.6)::

        phi_A(h/2) o Psi_B(h) o phi_A(h/2)

    * ``phi_A`` is the *exact* flow of ``f_A``: ``v1`` does not move under it, so ``z`` obeys
      a linear ODE with constant coefficients, solved by
      :func:`npmdm_cli.models.lugre.bristle_exponential`. Its rate ``sigma0 |v| / g(v)`` (the
      stiffness, Canudas de Wit et al. 1995; ``g`` the Stribeck curve of Eq. 3) therefore
      sets no step: the update is exact and contractive for any ``h``.
    * ``Psi_B`` is classic RK4 on ``f_B`` (the same stages as :func:`rk4_hold_ext`, with
      ``z`` held). The ``sigma1 dz/dt`` term is ``f_B``'s own: the bristle rate at the
      stage's velocity and the held ``z``, the same expression :func:`rates` uses, so the
      two sub-flows add up to exactly the RK4 scheme's vector field. Under ``f_B`` that term
      is not stiff: its ``dv`` derivative is at most ``(2 sigma1 + sigma2) / m``
      (:func:`npmdm_cli.models.lugre.stiffness_rate`).

    Order: Strang's composition of two flows approximated to orders >= 2 is second order
    (the local error is ``O(h^3)`` with the commutator ``[f_A, f_B]`` in the constant), so
    the scheme is second order where the vector field is smooth and not stiff.
    Pre-sliding (``a`` small): ``z' ~ v1`` and the pair (``phi_A``, ``Psi_B``) is
    position-Verlet on the spring ``sigma0``, stable for ``h sqrt(sigma0/m) < 2``, which the
    substep rule (``h lambda <= 1.39``) keeps; measured against ``solve_ivp`` the error
    falls 4x per halving of ``h`` (``tests/unit/models/test_lugre_exponential.py``). In
    steady sliding (``a h >> 1``) ``phi_A`` puts ``z`` on its steady value ``z_ss(v1)`` and
    the friction of ``Psi_B`` is Eq. (3) at the substep's starting velocity (``sigma1 z'``
    is then ~0): accurate, the error ``O(h g'(v) dv/dt)``. Between the two, at break-away
    and at every velocity reversal, ``z`` swings by ``2 g / sigma0`` (~40 nm) within a few
    samples while ``a h`` passes through 1; there the commutator carries ``a`` (order
    reduction), and ``|v1|`` has its kink: the error is first order and sits in ``z`` and
    the force (measured 4 % of the peak LuGre force at 25 mm/s with one 0.1 ms substep,
    0.1 % at 16; the position 1e-4 of its range). A finer ``plant.substeps`` reduces it.

    The two half steps ``phi_A(h/2)`` of consecutive substeps are not merged into one
    ``phi_A(h)`` (exact in exact arithmetic): the state after each sample is a full
    Strang step, and the plain-Python twin (``tests/reference/python_parts.py``) repeats it.
    """
    h = dt / substeps
    hh = 0.5 * h
    sig0, fc, fs = pe[E_S0], pp[P_FC], pp[P_FS]
    vs, dl = pp[P_VS], pp[P_DELTA]
    s0, s1, s2, s3, s4, s5 = s[0], s[1], s[2], s[3], s[4], s[5]
    for _ in range(substeps):
        s2 = bristle_exponential(s1, s2, hh, sig0, fc, fs, vs, dl)
        a0, a1, _, a3, a4, a5 = rates(s0, s1, s2, s3, s4, s5, u, pp, pe)
        b0, b1, _, b3, b4, b5 = rates(
            s0 + hh * a0, s1 + hh * a1, s2, s3 + hh * a3, s4 + hh * a4, s5 + hh * a5, u, pp, pe
        )
        c0, c1, _, c3, c4, c5 = rates(
            s0 + hh * b0, s1 + hh * b1, s2, s3 + hh * b3, s4 + hh * b4, s5 + hh * b5, u, pp, pe
        )
        d0, d1, _, d3, d4, d5 = rates(
            s0 + h * c0, s1 + h * c1, s2, s3 + h * c3, s4 + h * c4, s5 + h * c5, u, pp, pe
        )
        s0 += h / 6.0 * (a0 + 2.0 * b0 + 2.0 * c0 + d0)
        s1 += h / 6.0 * (a1 + 2.0 * b1 + 2.0 * c1 + d1)
        s3 += h / 6.0 * (a3 + 2.0 * b3 + 2.0 * c3 + d3)
        s4 += h / 6.0 * (a4 + 2.0 * b4 + 2.0 * c4 + d4)
        s5 += h / 6.0 * (a5 + 2.0 * b5 + 2.0 * c5 + d5)
        s2 = bristle_exponential(s1, s2, hh, sig0, fc, fs, vs, dl)
    s[0], s[1], s[2], s[3], s[4], s[5] = s0, s1, s2, s3, s4, s5


@njit(cache=True)
def hold_ext(s, u, pp, pe, dt, substeps):
    """The kernel's extended plant step: :func:`strang_hold_ext` for LuGre with the
    exponential bristle update, else :func:`rk4_hold_ext` (unchanged, bit for bit)."""
    if pe[E_LUGRE] > 1.5:
        strang_hold_ext(s, u, pp, pe, dt, substeps)
    else:
        rk4_hold_ext(s, u, pp, pe, dt, substeps)


@njit(cache=True)
def simulate_open_loop_ext(s0, u, pp, pe, dt, substeps):
    """Extended states at every sample for a held input sequence ``u`` (open loop, checks)."""
    n = u.shape[0]
    out = np.empty((n + 1, N_EXT_STATE))
    s = s0.copy()
    out[0] = s
    for k in range(n):
        hold_ext(s, u[k], pp, pe, dt, substeps)
        out[k + 1] = s
    return out


def rates_py(s: np.ndarray, u: float, pp: np.ndarray, pe: np.ndarray) -> np.ndarray:
    """:func:`rates` as a numpy vector (for ``scipy.integrate.solve_ivp`` references)."""
    return np.array(rates(s[0], s[1], s[2], s[3], s[4], s[5], u, pp, pe))


def linear_jacobian(pp: np.ndarray, pe: np.ndarray) -> np.ndarray:
    """Jacobian of :func:`rates` at rest, the friction linearised at ``v = 0``.

    LuGre in pre-sliding: ``z' = v1`` and ``F_r = sigma0 z + (sigma1 + sigma2) v1``;
    Stribeck: the slope of Eq. (3) at rest (:func:`friction.friction_slope_at_zero`, 0 for
    the exact sign, which is discontinuous rather than stiff). Unused states get a zero row.
    """
    jac = np.zeros((N_EXT_STATE, N_EXT_STATE))
    m1 = pe[E_M1]
    g = pp[P_KM] * pp[P_KR] * pe[E_ACT_GAIN]
    stiff = pp[P_STIFF] - (pe[E_POLY0 + 1] if pe[E_POLY_N] > 1 else 0.0)
    damp = pp[P_DAMP]
    jac[X_POS, X_VEL] = 1.0
    jac[X_VEL, X_POS] = -stiff / m1
    if pe[E_LUGRE] > 0.5:
        jac[X_Z, X_VEL] = 1.0
        jac[X_VEL, X_Z] = -pe[E_S0] / m1
        damp += pe[E_S1] + pe[E_S2]
    else:
        slope = friction_slope_at_zero(pp[P_FS], pp[P_SIGMA], int(pp[P_SIGN]), pp[P_KATG])
        damp += 0.0 if math.isinf(slope) else slope
    jac[X_VEL, X_VEL] = -damp / m1
    if pe[E_ACT_TAU] > 0.0:
        jac[X_I, X_I] = -lag_rate(pe[E_ACT_TAU])
        jac[X_VEL, X_I] = g / m1
    if pe[E_TWO_MASS] > 0.5:
        k12, d12, m2 = pe[E_K12], pe[E_D12], pe[E_M2]
        jac[X_VEL, X_POS] -= k12 / m1
        jac[X_VEL, X_VEL] -= d12 / m1
        jac[X_VEL, X_POS2] = k12 / m1
        jac[X_VEL, X_VEL2] = d12 / m1
        jac[X_POS2, X_VEL2] = 1.0
        jac[X_VEL2, X_POS] = k12 / m2
        jac[X_VEL2, X_VEL] = d12 / m2
        jac[X_VEL2, X_POS2] = -k12 / m2
        jac[X_VEL2, X_VEL2] = -d12 / m2
    return jac


def stiffness_eigenvalue_ext(pp: np.ndarray, pe: np.ndarray, v_max_m_s: float) -> float:
    """Largest rate (1/s) of the extended plant: ``|eig|`` of the rest Jacobian, and LuGre's
    sliding bristle rate ``sigma0 v_max / min(F_c, F_s)`` (:func:`lugre.stiffness_rate`).

    With the exponential bristle update (:func:`strang_hold_ext`) the sliding rate is left
    out (``z`` is advanced exactly); the pre-sliding spring ``sqrt(sigma0 / m)``, the
    damping ``(2 sigma1 + sigma2) / m`` of the frozen-``z`` step and the rest of the plant
    (the rest Jacobian) remain.
    """
    lam = float(np.max(np.abs(np.linalg.eigvals(linear_jacobian(pp, pe)))))
    if pe[E_LUGRE] > 0.5:
        lam = max(
            lam,
            stiffness_rate(
                pe[E_S0],
                pe[E_S1],
                pe[E_S2],
                pe[E_M1],
                pp[P_FC],
                pp[P_FS],
                v_max_m_s,
                exponential=bool(pe[E_LUGRE] > 1.5),
            ),
        )
    return lam


def required_substeps_ext(
    pp: np.ndarray, pe: np.ndarray, sample_time_s: float, v_max_m_s: float
) -> int:
    """Fewest RK4 substeps keeping ``h |lambda|`` inside half RK4's real stability interval.

    The rule of :func:`plant.required_substeps` applied to
    :func:`stiffness_eigenvalue_ext`; ``v_max_m_s`` is the largest speed expected (the
    kernel's caller takes a margin over the reference's).
    """
    lam = stiffness_eigenvalue_ext(pp, pe, v_max_m_s)
    return max(1, math.ceil(sample_time_s * lam / (SUBSTEP_SAFETY * RK4_STABLE_H_LAMBDA)))


#: Margin on the reference's speed for LuGre's sliding bristle rate, and the floor (m/s).
SPEED_MARGIN = 2.0
SPEED_FLOOR_M_S = 1e-3


def extended_substeps(
    plant: PlantParameters,
    sign: int,
    k_atg: float,
    extensions: dict[str, object],
    sample_time_s: float,
    reference_speed_m_s: float,
) -> int:
    """RK4 substeps per sample of the extended plant (:func:`required_substeps_ext`).

    ``sign`` is :func:`~npmdm_cli.models.friction.sign_code`'s, ``extensions`` the keywords
    of :func:`pack_extensions`. The speed that sets LuGre's bristle rate is
    ``max(2 |r_dot|_max, 1 mm/s)``.
    """
    pp = pack(plant, sign, k_atg)
    pe = pack_extensions(plant, **extensions)  # type: ignore[arg-type]
    v_max = max(SPEED_MARGIN * reference_speed_m_s, SPEED_FLOOR_M_S)
    return required_substeps_ext(pp, pe, sample_time_s, v_max)


__all__ = [
    "E_ACT_GAIN",
    "E_ACT_TAU",
    "E_LUGRE",
    "LUGRE_EXPONENTIAL",
    "LUGRE_INTEGRATORS",
    "LUGRE_RK4",
    "E_TWO_MASS",
    "N_EXT_PARAMS",
    "SPEED_FLOOR_M_S",
    "SPEED_MARGIN",
    "extended_substeps",
    "N_EXT_STATE",
    "hold_ext",
    "linear_jacobian",
    "pack_extensions",
    "rates",
    "rates_py",
    "required_substeps_ext",
    "rk4_hold_ext",
    "simulate_open_loop_ext",
    "stiffness_eigenvalue_ext",
    "strang_hold_ext",
]
