"""A second mass (structural mode) between the actuated and the measured body (not in the thesis).

The thesis models the axis as one rigid mass (Eq. 1). A flexible coupling between the
carriage that the coil drives (body 1, mass ``m_1``) and the body the interferometer reads
(body 2, the mirror/objective, mass ``m_2``) gives the classic non-collocated two-mass
model::

    m_1 x1'' = k_m k_r u - c x1 - d x1' - F_r(x1') + F_x(x1) - k12 (x1 - x2) - d12 (x1' - x2')
    m_2 x2'' =                                                 k12 (x1 - x2) + d12 (x1' - x2')

measured ``y = x2``. The guide friction ``F_r``, the spring ``c``, the damper ``d`` and the
position force ``F_x`` act on body 1 (the carriage runs in the guides and carries the
weight-compensation spring); ``m_1 = m - m_2`` keeps the total mass, so the rigid-body
behaviour below the mode is the Table-10 plant. The mode's frequency is
``sqrt(k12 (1/m_1 + 1/m_2)) / (2 pi)``. Source: the standard two-mass motion-system model,
e.g. R. Munnig Schmidt, G. Schitter, A. Rankers, J. van Eijk, *The Design of High
Performance Mechatronics*, 2nd ed., IOS Press 2014 (two-body dynamics, non-collocated
control).

Why it could or could not produce the machine's signatures (the errors of the thesis's
Tables 4-9, Chapter 5): c of ``e ~ c r_ddot`` is identical to 4
digits for modes of 85 Hz - 5 kHz, and non-collocated modes below ~600 Hz make the DOB loop
unstable (spectral radius 1.02-1.05). The measured error is a low-frequency property, so:
no to (a)-(e).
"""

from __future__ import annotations

import math

from pydantic import Field

from npmdm_cli.models.parameters import Positive, Strict
from npmdm_cli.util.jit import kernel_function


@kernel_function(inline=False)
def coupling_force(x1: float, v1: float, x2: float, v2: float, k12: float, d12: float) -> float:
    """``k12 (x1 - x2) + d12 (v1 - v2)`` (N): the force body 1 exerts on body 2."""
    return k12 * (x1 - x2) + d12 * (v1 - v2)


def mode_frequency_hz(m1: float, m2: float, k12: float) -> float:
    """Frequency of the free two-mass mode, ``sqrt(k12 (1/m_1 + 1/m_2)) / (2 pi)``."""
    return math.sqrt(k12 * (1.0 / m1 + 1.0 / m2)) / (2.0 * math.pi)


class TwoMassConfig(Strict):
    """A structural mode: the measured body ``m_2`` hangs on the actuated one by k12, d12."""

    measured_mass_kg: Positive = Field(description="m_2 (kg), less than the plant's mass")
    stiffness_N_per_m: float = Field(gt=0, le=1e12, description="k12")
    damping_N_s_per_m: float = Field(0.0, ge=0, le=1e7, description="d12")

    def values(self) -> tuple[float, float, float]:
        return self.measured_mass_kg, self.stiffness_N_per_m, self.damping_N_s_per_m


__all__ = ["TwoMassConfig", "coupling_force", "mode_frequency_hz"]
