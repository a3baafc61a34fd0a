"""The integral (gradient) MRAC law, Eq. (62) and (86).

``W_dot = Gamma phi s`` with ``s = e^T P B~``, ``e = x~ - x_m`` (Eq. 53, 62); with the
unknown input matrix the same law drives the extended regressor (Eq. 86). Discretised with
forward Euler, as Simulink's discrete integrator:
``W[k+1] = W[k] + Ts Gamma phi[k] s[k]``, and ``u_ad[k] = W[k]^T phi[k]``.

References: Lavretsky & Wise, *Robust and Adaptive Control* (2013), Ch. 9-10.
"""

from __future__ import annotations

from typing import Literal

from npmdm_cli.control.laws.base import LawConfig
from npmdm_cli.util.jit import kernel_function

NAME = "integral"
CODE = 1
#: False: the law is compiled into every loop; True: the loop compiles it only for the runs
#: that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = False


class Config(LawConfig):
    """Integral MRAC (presets ``old_mrac``, ``new_mrac``, ``mrac_un``, ``taylor_mrac``, ...)."""

    law: Literal["integral"] = "integral"


@kernel_function
def step(w, phi, s, gain, ts):
    """``W += Ts Gamma phi s`` (Eq. 62, 86), forward Euler, in place."""
    for i in range(w.shape[0]):
        w[i] += ts * gain[i] * phi[i] * s
