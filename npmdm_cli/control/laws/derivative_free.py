"""The derivative-free law (DFMRAC), Eq. (102)-(104), (136)-(141), (181)-(182).

``W(t) = Omega_1 W(t - tau) + K_2 phi(t) s(t)`` (Eq. 102) with ``0 <= Omega_1 < 1``
diagonal (Eq. 103) and ``s = e^T P B~`` (Eq. 104). The kernel evaluates it at every sample
with ``tau`` a whole number of samples (``delay_samples``, default one) and keeps
``W(t - tau)`` in a ring buffer; ``K_2`` has no ``Ts``. Unlike the integral laws it updates
``W`` *before* ``u_ad = W^T phi`` is formed.

References: Yucelen & Calise, "Derivative-free model reference adaptive control", AIAA
JGCD 34(4), 2011; the thesis, Section 3.2.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from npmdm_cli.control.laws.base import LawConfig, one_per_feature
from npmdm_cli.util.jit import kernel_function

NAME = "derivative_free"
CODE = 2
#: False: the law is compiled into every loop; True: the loop compiles it only for the runs
#: that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = False


class Config(LawConfig):
    """DFMRAC (presets ``dfmrac``, ``dfmrac_un``, ``dfmrac_reduced``, ``taylor_dfmrac``)."""

    KERNEL_PARAMS = (("delay_samples", "i8"),)

    law: Literal["derivative_free"] = "derivative_free"
    omega: list[Annotated[float, Field(ge=0, lt=1)]] | None = Field(
        None, description="Omega_1 / Xi diagonal (Eq. 103): 0 <= omega < 1"
    )
    delay_samples: int = Field(1, ge=1, le=100_000, description="tau of Eq. (102) in samples")

    def omega_override(self) -> tuple[float, ...] | None:
        return tuple(self.omega) if self.omega is not None else None

    @field_validator("omega", mode="before")
    @classmethod
    def _omega_list(cls, value: object, info: ValidationInfo) -> object:
        return one_per_feature(value, info, "omega values")

    @model_validator(mode="after")
    def _omega_shape(self) -> Config:
        _, feats, _, omega = self.law_features_gains()
        if len(omega) != len(feats):
            raise ValueError(f"omega: {len(omega)} values for {len(feats)} features {list(feats)}")
        return self


@kernel_function
def step(w, phi, s, gain, omega, hist, k):
    """``W = Omega_1 W(t - tau) + K_2 phi s`` (Eq. 102), with ``W(t - tau)`` in ``hist``.

    ``hist`` has ``tau`` rows (samples); row ``k mod tau`` holds ``W`` of ``tau`` samples
    ago and receives the new ``W``.
    """
    slot = k % hist.shape[0]
    for i in range(w.shape[0]):
        w[i] = omega[i] * hist[slot, i] + gain[i] * phi[i] * s
        hist[slot, i] = w[i]
