"""Actuator dynamics: a first-order amplifier/coil lag and a gain error (not in the thesis).

The thesis's plant (Eq. 1-2) takes the force ``k_m k_r u`` instantly from the dSPACE output
``u``. A current amplifier driving the voice coil has a finite bandwidth, and its gain (or
``k_m``) may differ from the nominal one. Modelled as::

    tau_a di/dt = u_d - i          (first-order lag; i = u_d when tau_a = 0)
    F_act       = lambda_a k_m k_r i

with ``u_d`` the control after the transport delay ``plant.input_delay_samples`` (the delay
exists already in the kernel and is reused), ``i`` the amplifier output in units of ``u``
and ``lambda_a`` the gain scale (1 = no error). The coil's electrical time constant
``L / R`` of a current-driven voice coil is the standard first-order actuator model
(e.g. R. Munnig Schmidt, G. Schitter, A. Rankers, J. van Eijk, *The Design of High
Performance Mechatronics*, 2nd ed., IOS Press 2014, the chapters on electromagnetic
actuators and power amplifiers).

Why it could or could not produce the machine's signatures (the errors of the thesis's
Tables 4-9, Chapter 5): a 1 ms lag or a delay of 1-5 samples
leaves the coefficient c of ``e ~ c r_ddot`` unchanged to 4 digits (2.59e-8 ... 2.06e-7 s^2
against the machine's 1.4e-4), because the DOB and the integrator absorb them; a gain error
acts like a force ``(lambda_a - 1) k_m k_r u``, which §2 bounds (1260 N would be needed under
the DOB). So: no to (a)-(e).
"""

from __future__ import annotations

from pydantic import Field

from npmdm_cli.models.parameters import Strict
from npmdm_cli.util.jit import kernel_function


@kernel_function(inline=False)
def amplifier_rate(i: float, u: float, tau_s: float) -> float:
    """``di/dt = (u - i) / tau_a``; 0 when the lag is off (``tau_a = 0``)."""
    if tau_s > 0.0:
        return (u - i) / tau_s
    return 0.0


@kernel_function(inline=False)
def amplifier_output(i: float, u: float, tau_s: float) -> float:
    """The amplifier's output driving the coil: the lag state ``i``, or ``u`` without lag."""
    if tau_s > 0.0:
        return i
    return u


def lag_rate(tau_s: float) -> float:
    """``1 / tau_a`` (1/s), the eigenvalue magnitude the lag adds (0 when off)."""
    return 1.0 / tau_s if tau_s > 0.0 else 0.0


class ActuatorConfig(Strict):
    """Amplifier/coil lag ``tau_a di/dt = u - i`` and force ``gain_scale k_m k_r i``."""

    time_constant_s: float = Field(0.0, ge=0, le=1.0, description="tau_a; 0 = no lag")
    gain_scale: float = Field(1.0, gt=0, le=10.0, description="actual / nominal k_m k_r")

    @property
    def active(self) -> bool:
        return self.time_constant_s > 0.0 or self.gain_scale != 1.0


__all__ = ["ActuatorConfig", "amplifier_output", "amplifier_rate", "lag_rate"]
