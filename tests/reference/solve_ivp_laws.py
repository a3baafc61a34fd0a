"""The adaptive laws and features of the continuous loop (``solve_ivp_loop.py``).

Which laws the continuous loop models (:data:`ODE_LAWS`: the integral law, Eq. (62), and
its robust variants, whose weights are ODE states) and which it runs as PI-SFC alone
(:data:`PI_SFC_LAWS`: no law, and the derivative-free law, a delay equation); the
regressor ``phi`` (Eq. 39, 46-47, 77, 135, 184, 187) and each ODE law's ``W'``. A newly
registered law needs its branch here (:func:`check_law` refuses it until then).

Not part of the package: ``solve_ivp_loop.py`` loads this file from beside it.
"""

from __future__ import annotations

import math
from pathlib import Path

from npmdm_cli.bench import load_module
from npmdm_cli.control.features import (
    F_BETA4,
    F_BETA5,
    F_ONE,
    F_R,
    F_RD,
    F_RDD,
    F_UN,
    F_X1,
    F_X1SQ,
    F_X1X2,
    F_X2,
    F_X2SQ,
    F_XI,
)
from npmdm_cli.control.laws import (
    LAWS,
    dead_zone,
    derivative_free,
    e_mod,
    integral,
    none,
    projection,
    sigma,
)

#: Laws whose update is an ODE, as the loop's model names them: their weights are states.
ODE_LAWS: dict[int, str] = {
    integral.CODE: "integral",
    sigma.CODE: "sigma",
    e_mod.CODE: "e-mod",
    projection.CODE: "projection",
    dead_zone.CODE: "dead-zone",
}
#: Laws run as PI-SFC alone, with what the model then says.
PI_SFC_LAWS: dict[int, str] = {
    none.CODE: "",
    derivative_free.CODE: " (derivative-free law is not an ODE)",
}

#: python_parts.py, beside this file (its projection operator, Lavretsky & Wise 2013, is
#: the one both references use; registered under the name python_loop.py gives it)
_PARTS = load_module(Path(__file__).with_name("python_parts.py"), "npmdm_reference_python_parts")


def check_law(law: int) -> None:
    """Refuse a law code this loop does not model (a new law needs its branch here)."""
    if law not in ODE_LAWS and law not in PI_SFC_LAWS:
        names = {c: n for n, c in LAWS.items()}
        raise ValueError(
            f"solve_ivp baseline: law {names.get(law, law)!r} is not modelled "
            f"(ODE laws: {sorted(ODE_LAWS.values())}; PI-SFC only: none, derivative_free)"
        )


def sign_approx(v: float, mode: int, katg: float) -> float:
    """``sign(v)`` (``mode`` 0) or its arctangent approximation ``(2/pi) atan(k_atg v)``."""
    if mode == 0:
        return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    return 0.6366197723675814 * math.atan(katg * v)


def feature_vector(feats, y, v, xi, un, r, rd, rdd, vs, de, katg, fsign):
    """``phi``: the value of each feature code of ``feats`` (Stribeck shape ``vs``, ``de``)."""
    phi = []
    for code in feats:
        if code == F_X1:
            phi.append(y)
        elif code == F_X2:
            phi.append(v)
        elif code == F_ONE:
            phi.append(1.0)
        elif code == F_BETA4:
            phi.append((1.0 - math.exp(-(abs(v / vs) ** de))) * sign_approx(v, fsign, katg))
        elif code == F_BETA5:
            phi.append(math.exp(-(abs(v / vs) ** de)) * sign_approx(v, fsign, katg))
        elif code == F_X1SQ:
            phi.append(y * y)
        elif code == F_X2SQ:
            phi.append(v * v)
        elif code == F_X1X2:
            phi.append(y * v)
        elif code == F_UN:
            phi.append(un)
        elif code == F_XI:
            phi.append(xi)
        elif code == F_R:
            phi.append(r)
        elif code == F_RD:
            phi.append(rd)
        elif code == F_RDD:
            phi.append(rdd)
        else:
            raise ValueError(f"solve_ivp baseline: no branch for feature code {code}")
    return phi


def weight_rates(law, w, phi, s, gain, sigma_leak, mu, wmax, eps, e0):
    """``W'`` of ODE law ``law`` (:data:`ODE_LAWS`) at weights ``w``, regressor ``phi``, ``s``."""
    nf = len(w)
    if law == integral.CODE:
        return [gain[i] * phi[i] * s for i in range(nf)]
    if law == sigma.CODE:
        return [gain[i] * (phi[i] * s - sigma_leak * w[i]) for i in range(nf)]
    if law == e_mod.CODE:
        return [gain[i] * (phi[i] * s - mu * abs(s) * w[i]) for i in range(nf)]
    if law == projection.CODE:
        return _PARTS.project(w, [p * s for p in phi], gain, wmax, eps)  # Proj(W, Gamma y)
    if law == dead_zone.CODE:
        return [gain[i] * phi[i] * s if abs(s) > e0 else 0.0 for i in range(nf)]
    raise ValueError(f"solve_ivp baseline: no branch for law code {law}")
