"""The projection operator: the integral law kept inside a ball ``|W| <= W_max (1+eps)^-1/2``.

``W_dot = Proj(W, Gamma phi s)`` with the convex function
``f(W) = ((1 + eps) |W|^2 - W_max^2) / (eps W_max^2)``: where ``f > 0`` and the update
points outwards, its component along ``grad f`` is scaled down by ``f``
(Lavretsky & Wise, *Robust and Adaptive Control*, 2013, Ch. 11.4; Pomet & Praly 1992).
Forward Euler, like Eq. (62).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from npmdm_cli.control.laws.base import LawConfig, Positive
from npmdm_cli.util.jit import kernel_function

NAME = "projection"
CODE = 5
#: True: the loop compiles this law only for the runs that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = True


class Config(LawConfig):
    """Projection MRAC (preset ``proj_mrac``)."""

    KERNEL_PARAMS = (("w_max", "f8"), ("epsilon", "f8"))

    law: Literal["projection"] = "projection"
    w_max: Positive = Field(1.0, description="projection bound on |W|")
    epsilon: Positive = Field(0.1, description="projection tolerance")


@kernel_function
def project(w, y, gamma, wmax, eps, out):
    """``Proj(W, Gamma y)`` into ``out`` (already multiplied by ``Gamma``).

    ``grad f = 2 (1 + eps) W / (eps W_max^2)``; the update is
    ``Gamma y - f (grad f^T Gamma y) / (grad f^T Gamma grad f) Gamma grad f`` when
    ``f > 0`` and ``grad f^T Gamma y > 0``, else ``Gamma y``.
    """
    n = w.shape[0]
    ww = 0.0
    for i in range(n):
        ww += w[i] * w[i]
    f = ((1.0 + eps) * ww - wmax * wmax) / (eps * wmax * wmax)
    gy = 0.0  # grad_f^T Gamma y
    gg = 0.0  # grad_f^T Gamma grad_f
    scale = 2.0 * (1.0 + eps) / (eps * wmax * wmax)
    for i in range(n):
        gi = scale * w[i]
        gy += gi * gamma[i] * y[i]
        gg += gi * gamma[i] * gi
    for i in range(n):
        out[i] = gamma[i] * y[i]
    if f > 0.0 and gy > 0.0 and gg > 0.0:
        c = f * gy / gg
        for i in range(n):
            out[i] -= c * gamma[i] * scale * w[i]


@kernel_function
def step(w, phi, s, gain, ts, w_max, epsilon, scratch):
    """``W += Ts Proj(W, Gamma phi s)``; overwrites ``phi`` with ``phi s``."""
    for i in range(w.shape[0]):
        phi[i] = phi[i] * s
    project(w, phi, gain, w_max, epsilon, scratch)
    for i in range(w.shape[0]):
        w[i] += ts * scratch[i]
