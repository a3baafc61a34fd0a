"""e-modification: leakage proportional to the error, ``W_dot = Gamma (phi s - mu |s| W)``.

Narendra & Annaswamy, "A new adaptive law for robust adaptation without persistent
excitation", IEEE TAC 32(2), 1987; a robust baseline against the drift of Eq. (62). The
leakage ``mu |s|`` is taken implicitly,
``W[k+1] = (W[k] + Ts Gamma phi s) / (1 + Ts Gamma mu |s|)`` (stable for any gain).
``mu`` is large because ``s`` is tiny (``e`` in metres).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from npmdm_cli.control.laws.base import LawConfig, Positive
from npmdm_cli.util.jit import kernel_function

NAME = "e_mod"
CODE = 4
#: True: the loop compiles this law only for the runs that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = True


class Config(LawConfig):
    """e-MRAC (preset ``e_mrac``)."""

    KERNEL_PARAMS = (("mu", "f8"),)

    law: Literal["e_mod"] = "e_mod"
    mu: Positive = Field(1.0e6, description="e-modification rate (s is tiny: e in metres)")


@kernel_function
def step(w, phi, s, gain, ts, mu):
    """``W = (W + Ts Gamma phi s) / (1 + Ts Gamma mu |s|)``, in place."""
    leak = mu * abs(s)
    for i in range(w.shape[0]):
        w[i] = (w[i] + ts * gain[i] * phi[i] * s) / (1.0 + ts * gain[i] * leak)
