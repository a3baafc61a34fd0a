"""LuGre dynamic friction with pre-sliding, on the Stribeck curve of Eq. (3).

The bristle model of Canudas de Wit, Olsson, Åström and Lischinsky (1995)::

    dz/dt = v - sigma0 |v| z / g(v)
    F_r   = sigma0 z + sigma1 dz/dt + sigma2 v
    g(v)  = F_c + (F_s - F_c) exp(-|v / v_s|^delta)

``g`` is the Stribeck curve of thesis Eq. (3) (one implementation:
:func:`npmdm_cli.models.friction.stribeck_shape`), ``z`` the mean bristle deflection (m).

* **Steady sliding** (constant ``v``, ``dz/dt = 0``): ``z = g(v) sign(v) / sigma0`` and
  ``F_r = g(v) sign(v) + sigma2 v``, which is Eq. (3) with the exact sign and
  ``sigma = sigma2``; hence the default ``sigma2`` is the plant's viscous term (Table 10:
  1 N s/m).
* **Pre-sliding** (``|x| << F_c / sigma0``): ``z ~ x`` and ``F_r ~ sigma0 x + (sigma1 +
  sigma2) v``, a spring and a damper. The bristles slide once the deflection reaches
  ``g / sigma0`` (F_c = 2.5 N, sigma0 = 2e6 N/m: 1.25 µm), so the force saturates near F_s.

Why it could or could not produce the machine's signatures (the errors of the thesis's
Tables 4-9, Chapter 5): it is a force on the stage. Under the classical DOB the
PI-SFC error of Tables 5/9 at 1 mm would need a disturbance of ~1260 N, 190x the actuator
range of [-3.6, 6.75] N, and sliding friction is bounded by F_s = 5 N independent of the
amplitude while the measured error is linear in the amplitude to 3 % from 10 µm to 5 mm; so
it cannot make signature (a) e ~ 1.4e-4 s^2 r_ddot, (b) the omega^2 law nor (c) the adaptive
reduction. In pre-sliding it is a spring sigma0 x, and under the DOB ``|e/F| ~ omega^2``:
with sigma0 = 2e6 N/m (or 4.5e6 with the opposite sign of the velocity mismatch) it fits
the 2-3x excess of Table 7 at 100 nm, 1-2 Hz, with an RMS log error of 0.22 (signature d),
with a spring force of 0.2-0.45 N inside the saturation. It should also give reversal peaks
(Figure 60's max/RMSE = 5.5, signature e, partly).

**Stiction and the saturation.** LuGre holds the stage until the applied force exceeds
``g(0) = F_s``; Eq. (3) with the atan sign of Section 1.4.2 has no such threshold. With
Table 10's F_s = 5 N and the saturation's downward force ``-0.4 k_m k_r = -3.6 N`` the
stage cannot break away downwards: measured in the closed loop (1 mm sine, classical DOB),
it sticks at the first top and RMSE = 1.2-1.4 mm. With F_s = 3 N it moves, with reversal
peaks: PI-SFC RMSE 138 / 589 / 1032 nm and max 1.2 / 3.1 / 4.8 µm at 0.25 / 1 / 2 Hz, not
the machine's omega^2 law (236 / 3667 / 14553 nm).

State stiffness: ``dz/dt`` has the eigenvalue ``-sigma0 |v| / g(v)`` while sliding, and the
pre-sliding spring adds ``sqrt(sigma0 / m)`` (2e6 N/m on 1.7 kg: 172 Hz);
:func:`stiffness_rate` bounds both for the RK4 substep rule.

**Exponential bristle update** (``plant.lugre.integrator: exponential``). At a frozen ``v``
the bristle equation is linear in ``z``: ``dz/dt = -a (z - z_ss)`` with the relaxation rate
``a = sigma0 |v| / g(v)`` and the steady deflection ``z_ss = g(v) sign(v) / sigma0``, so
:func:`bristle_exponential` advances it exactly over ``tau``::

    z+ = z_ss + (z - z_ss) exp(-a tau) = z + (z_ss - z) (1 - exp(-a tau))

written with ``expm1`` (no cancellation when ``a tau`` is small; ``v = 0``: ``dz/dt = 0``,
``z`` is frozen). ``z+`` is a convex combination of ``z`` and ``z_ss``, so the bound
``|z| <= F_s / sigma0`` of Canudas de Wit et al. (1995, Property 1) holds exactly for any
``tau``: the sliding rate ``a`` (10^6 1/s at 25 mm/s with sigma0 = 2.9e6 N/m) does not
limit the step, as it would an explicit one. :func:`npmdm_cli.models.extended_plant.strang_hold_ext` composes it with
RK4 for the mechanical states (Strang splitting); :func:`stiffness_rate` then leaves ``a``
out.

The options (``plant.lugre``) are :class:`LugreConfig`; the functions marked as kernel
functions (:func:`npmdm_cli.util.jit.kernel_function`) are plain Python until the engine
compiles them, so that the configuration imports this module without numba.

References
----------
C. Canudas de Wit, H. Olsson, K. J. Åström, P. Lischinsky, "A new model for control of
systems with friction", IEEE Trans. Automatic Control 40(3):419-425, 1995, Eq. (2)-(5).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field

from npmdm_cli.models.friction import stribeck_shape
from npmdm_cli.models.parameters import NonNegative, PlantParameters, Strict
from npmdm_cli.util.jit import kernel_function


@kernel_function(inline=False)
def stribeck_level(v: float, coulomb: float, static: float, v_s: float, delta: float) -> float:
    """``g(v) = F_c + (F_s - F_c) exp(-|v/v_s|^delta)`` (N): the magnitude of Eq. (3)."""
    return coulomb + (static - coulomb) * stribeck_shape(v, v_s, delta)


@kernel_function(inline=False)
def bristle_rate(
    v: float, z: float, sigma0: float, coulomb: float, static: float, v_s: float, delta: float
) -> float:
    """``dz/dt = v - sigma0 |v| z / g(v)`` (m/s), Canudas de Wit et al. (1995) Eq. (2)."""
    return v - sigma0 * abs(v) * z / stribeck_level(v, coulomb, static, v_s, delta)


@kernel_function(inline=False)
def bristle_exponential(
    v: float,
    z: float,
    tau: float,
    sigma0: float,
    coulomb: float,
    static: float,
    v_s: float,
    delta: float,
) -> float:
    """``z`` after ``tau`` seconds of :func:`bristle_rate` at the frozen velocity ``v`` (exact).

    ``z + (z_ss - z) (1 - exp(-a tau))`` with ``a = sigma0 |v| / g(v)`` and ``z_ss = g(v)
    sign(v) / sigma0`` (module docstring); ``v = 0`` leaves ``z`` unchanged.
    """
    if v == 0.0:
        return z
    g = stribeck_level(v, coulomb, static, v_s, delta)
    z_ss = math.copysign(g, v) / sigma0
    return z - (z_ss - z) * math.expm1(-sigma0 * abs(v) * tau / g)


@kernel_function(inline=False)
def lugre_force(
    v: float, z: float, zdot: float, sigma0: float, sigma1: float, sigma2: float
) -> float:
    """``F_r = sigma0 z + sigma1 dz/dt + sigma2 v`` (N), Canudas de Wit et al. (1995) Eq. (3)."""
    return sigma0 * z + sigma1 * zdot + sigma2 * v


def steady_state_force(
    v: float, coulomb: float, static: float, sigma2: float, v_s: float, delta: float
) -> float:
    """Steady-state LuGre force at constant ``v``: ``g(v) sign(v) + sigma2 v`` (Eq. 3, exact sign)."""
    if v == 0.0:
        return 0.0
    return math.copysign(stribeck_level(v, coulomb, static, v_s, delta), v) + sigma2 * v


def stiffness_rate(
    sigma0: float,
    sigma1: float,
    sigma2: float,
    mass_kg: float,
    coulomb: float,
    static: float,
    v_max: float,
    exponential: bool = False,
) -> float:
    """Largest rate (1/s) the LuGre terms add to the plant: bounds the RK4 step.

    The larger of the sliding bristle eigenvalue ``sigma0 v_max / min(F_c, F_s)``, the
    pre-sliding spring-damper's ``|lambda|`` of ``m s^2 + (sigma1 + sigma2) s + sigma0``,
    i.e. ``(sigma1 + sigma2) / m`` or ``sqrt(sigma0 / m)``, whichever is larger.

    ``exponential``: ``z`` is advanced by :func:`bristle_exponential`, so the sliding
    eigenvalue drops out. What RK4 still sees is the mechanical step at a frozen ``z``,
    whose damping ``d(sigma1 dz/dt + sigma2 v)/dv = sigma1 (1 - sigma0 z sign(v) / g (1 -
    v g'/g)) + sigma2`` is bounded by ``(2 sigma1 + sigma2) / m`` for ``|sigma0 z| <= g``
    (up to ``v g'/g``, a few tenths at most), and the spring ``sqrt(sigma0 / m)``, which
    the splitting treats like the Stormer-Verlet scheme (stable for ``h omega < 2``, inside
    the RK4 rule's ``h lambda <= 1.39``).
    """
    spring = math.sqrt(sigma0 / mass_kg)
    if exponential:
        return max((2.0 * sigma1 + sigma2) / mass_kg, spring)
    g_min = min(coulomb, static)
    sliding = sigma0 * abs(v_max) / g_min
    damp = (sigma1 + sigma2) / mass_kg
    return max(sliding, damp, spring)


class LugreConfig(Strict):
    """LuGre bristle parameters (Canudas de Wit et al., IEEE TAC 40(3):419-425, 1995).

    The model is :mod:`npmdm_cli.models.lugre`. Defaults: sigma0 = 2e6 N/m (fits Table 7's
    100 nm excess), sigma1 = 1e3 N s/m (damping ratio ~0.25 of the 172 Hz bristle mode on
    1.7 kg), sigma2 = the plant's viscous term, so that the steady state is Eq. (3). Ignored
    unless ``plant.friction_model`` is ``lugre``.
    """

    sigma0_N_per_m: float = Field(2.0e6, gt=0, le=1e9, description="bristle stiffness")
    sigma1_N_s_per_m: float = Field(1.0e3, ge=0, le=1e6, description="bristle damping")
    sigma2_N_s_per_m: NonNegative | None = Field(None, description="default: plant viscous term")
    integrator: Literal["rk4", "exponential"] = Field(
        "rk4", description="rk4: z in the plant's RK4; exponential: exact z step (Strang split)"
    )

    def values(self, plant: PlantParameters) -> tuple[float, float, float]:
        """``(sigma0, sigma1, sigma2)`` with sigma2 defaulted to the plant's viscous term."""
        s2 = self.sigma2_N_s_per_m
        s2 = plant.friction.viscous_N_s_per_m if s2 is None else s2
        return self.sigma0_N_per_m, self.sigma1_N_s_per_m, s2


__all__ = [
    "LugreConfig",
    "bristle_exponential",
    "bristle_rate",
    "lugre_force",
    "steady_state_force",
    "stiffness_rate",
    "stribeck_level",
]
