"""sigma-modification: the integral law with constant leakage.

``W_dot = Gamma (phi s - sigma W)`` (Ioannou & Kokotovic, *Adaptive Systems with Reduced
Models*, 1983; Ioannou & Sun, *Robust Adaptive Control*, 1996, Sec. 8.4.1); a robust
baseline against the parameter drift of Eq. (62) under noise (Sections 3.1, 4.2). The
leakage is taken implicitly, ``W[k+1] = (W[k] + Ts Gamma phi s) / (1 + Ts Gamma sigma)``,
stable for any ``Ts Gamma sigma`` (explicit Euler diverges once it exceeds 2, e.g.
``Gamma = 1e6``, ``sigma = 0.1``).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from npmdm_cli.control.laws.base import LawConfig, Positive
from npmdm_cli.util.jit import kernel_function

NAME = "sigma"
CODE = 3
#: True: the loop compiles this law only for the runs that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = True


class Config(LawConfig):
    """sigma-MRAC (preset ``sigma_mrac``)."""

    KERNEL_PARAMS = (("sigma", "f8"),)

    law: Literal["sigma"] = "sigma"
    sigma: Positive = Field(1.0e-4, description="sigma-modification leakage (1/s per unit gain)")


@kernel_function
def step(w, phi, s, gain, ts, sigma):
    """``W = (W + Ts Gamma phi s) / (1 + Ts Gamma sigma)``, in place."""
    for i in range(w.shape[0]):
        w[i] = (w[i] + ts * gain[i] * phi[i] * s) / (1.0 + ts * gain[i] * sigma)
