"""Dead-zone modification: the integral law, switched off while ``|s|`` is below ``e0``.

``W_dot = Gamma phi s`` if ``|s| > e0``, else ``W_dot = 0``, with ``s = e^T P B~`` of
Eq. (62)/(104) (Peterson & Narendra, "Bounded error adaptive control", IEEE TAC 27(6),
1982; Narendra & Annaswamy, *Stable Adaptive Systems*, 1989, Ch. 8.4; Lavretsky & Wise,
*Robust and Adaptive Control*, 2013, Ch. 11.2). Noise keeps ``s`` from ever being zero, and
the integral law integrates the noise's correlation with ``phi`` for ever (the drift of
Sections 3.1, 4.2); inside the zone the weights hold still, so a tracking error at the
noise level cannot drive them.

The zone is on ``|s|``, not on ``|e|``: ``s`` is the one scalar that drives every law of the
thesis (Eq. 62, 86, 104), so one threshold with one unit bounds the update directly,
whereas ``e = x~ - x_m`` mixes metres, m/s and m s and its norm is dominated by the noisy
velocity estimate. Forward Euler, like Eq. (62): outside the zone the step is the integral
law's, bit for bit.

The default ``e0 = 8e-8`` is 6.4 standard deviations of ``s`` under the Section 4.2 noise
(1 nm; ``std(s) = 1.25e-8`` measured with the new MRAC, 100 nm sine at 5 rad/s, seed 1), so
noise alone leaves the zone about once in 1e10 samples. The price is the textbook one: an
error whose ``|s|`` stays below ``e0`` is not adapted to (in that noisy 100 nm set-up the
weights never leave 0).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from npmdm_cli.control.laws.base import LawConfig, Positive
from npmdm_cli.util.jit import kernel_function

NAME = "dead_zone"
CODE = 6
#: True: the loop compiles this law only for the runs that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = True


class Config(LawConfig):
    """Dead-zone MRAC (preset ``deadzone_mrac``)."""

    KERNEL_PARAMS = (("e0", "f8"),)

    law: Literal["dead_zone"] = "dead_zone"
    e0: Positive = Field(
        8.0e-8,
        description="dead-zone width on |s| = |e^T P B~| (s in the units of e, mostly m s); "
        "no adaptation while |s| <= e0",
    )


@kernel_function
def step(w, phi, s, gain, ts, e0):
    """``W += Ts Gamma phi s`` when ``|s| > e0``; unchanged inside the zone."""
    if abs(s) > e0:
        for i in range(w.shape[0]):
            w[i] += ts * gain[i] * phi[i] * s
