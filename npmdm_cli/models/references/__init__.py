"""Reference trajectories r(t) with analytic derivatives for the NPMDM vertical axis.

Every generator returns ``(r, rd, rdd)``: position [m], velocity [m/s] and acceleration
[m/s^2] in closed form. The derivatives feed the reference vector
:math:`\\tilde{\\mathbf{Y}}(t) = [r, \\dot r, \\ddot r]^T` of the feed-forward controller
(thesis Section 1.4.5, Equations (25)-(27)) and :math:`\\tilde{\\mathbf{y}} = [r, \\dot r]^T`
of the PI-SFC with feed-forward, Equation (28). The thesis obtains them on the machine
with the second-order differentiating filter of Section 1.4.3; in simulation they are
exact.

* :func:`sine` - the sine references of Section 5.1 (:func:`unit_sine` and
  :func:`scaled_sine` split it for sweeps over the amplitude).
* :func:`constant` - a set point.
* :func:`multi_step`, :func:`double_step` - the step references of Section 5.2.
* :func:`velocity_segments` - constant-velocity runs in both directions over a log-spaced
  velocity range, the friction-identification experiment the outlook asks for (Chapter 6).

Section 5.2 ("Step reference tests") describes the steps as having "a smooth behaviour
between the stationary points", with a transition time set by a maximum velocity. With
v_max = 1 mm/s it reports that a 10 um double step peaks below 0.05 mm/s (Figure 79), a
1 mm double step below 0.75 mm/s (Figure 80), and that in the multi-step test a 3 mm step
reaches 1 mm/s and cruises from about 10 s to 11.5 s (Figure 81). Figures 53-54 sweep the
maximum velocity from 1 to 5 mm/s for a fixed 10 mm step, and all of these velocities are
reached. The thesis does not state the acceleration or jerk of its generator; the defaults
below are chosen to reproduce those statements (see the comments on
:data:`DEFAULT_A_MAX_M_S2` and :data:`DEFAULT_J_MAX_M_S3`).

One module per kind: :mod:`~.periodic` (sine, constant), :mod:`~.steps` (multi-step,
double step), :mod:`~.segments` (velocity segments), on the moves of :mod:`~.moves`. Their
parameters as the ``reference`` section of a config: the pydantic kinds of :mod:`~.kinds`
(not imported here; it builds on these modules).

Here a step is a time-optimal rest-to-rest move bounded by v_max, a_max and, optionally,
jerk j_max: a seven-segment S-curve (jerk-limited) or a three-segment trapezoid
(acceleration-limited, ``j_max=None``).
"""

from __future__ import annotations

from npmdm_cli.models.references.moves import (
    DEFAULT_A_MAX_M_S2,
    DEFAULT_ACCEL_EXPONENT,
    DEFAULT_J_MAX_M_S3,
    DEFAULT_JERK_EXPONENT,
    DEFAULT_V_MAX_M_S,
    Profile,
    move_duration,
    scaled_limits,
)
from npmdm_cli.models.references.periodic import UnitSine, constant, scaled_sine, sine, unit_sine
from npmdm_cli.models.references.segments import (
    VelocitySegments,
    velocity_levels,
    velocity_segments,
    velocity_segments_duration,
)
from npmdm_cli.models.references.steps import (
    MultiStep,
    double_step,
    multi_step,
    multi_step_duration,
)

__all__ = [
    "DEFAULT_ACCEL_EXPONENT",
    "DEFAULT_A_MAX_M_S2",
    "DEFAULT_JERK_EXPONENT",
    "DEFAULT_J_MAX_M_S3",
    "DEFAULT_V_MAX_M_S",
    "MultiStep",
    "Profile",
    "UnitSine",
    "VelocitySegments",
    "constant",
    "double_step",
    "move_duration",
    "multi_step",
    "multi_step_duration",
    "scaled_limits",
    "scaled_sine",
    "sine",
    "unit_sine",
    "velocity_levels",
    "velocity_segments",
    "velocity_segments_duration",
]
