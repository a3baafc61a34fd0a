"""Reference trajectories r(t) with analytic derivatives for the NPMDM vertical axis.

Every generator returns ``(r, rd, rdd)``: position [m], velocity [m/s] and acceleration
[m/s^2] in closed form. The derivatives feed the reference vector
:math:`\\tilde{\\mathbf{Y}}(t) = [r, \\dot r, \\ddot r]^T` of the feed-forward controller
(thesis Section 1.4.5, Equations (25)-(27)) and :math:`\\tilde{\\mathbf{y}} = [r, \\dot r]^T`
of the PI-SFC with feed-forward, Equation (28). The thesis obtains them on the machine
with the second-order differentiating filter of Section 1.4.3; in simulation they are
exact.

* :func:`~.periodic.sine` - the sine references of Section 5.1 (:func:`~.periodic.unit_sine`
  and :func:`~.periodic.scaled_sine` split it for sweeps over the amplitude).
* :func:`~.periodic.constant` - a set point.
* :func:`~.steps.multi_step`, :func:`~.steps.double_step` - the step references of
  Section 5.2.
* :func:`~.segments.velocity_segments` - constant-velocity runs in both directions over a
  log-spaced velocity range, the friction-identification experiment the outlook asks for
  (Chapter 6).

Section 5.2 ("Step reference tests") describes the steps as having "a smooth behaviour
between the stationary points", with a transition time set by a maximum velocity. With
v_max = 1 mm/s it reports that a 10 um double step peaks below 0.05 mm/s (Figure 79), a
1 mm double step below 0.75 mm/s (Figure 80), and that in the multi-step test a 3 mm step
reaches 1 mm/s and cruises from about 10 s to 11.5 s (Figure 81). Figures 53-54 sweep the
maximum velocity from 1 to 5 mm/s for a fixed 10 mm step, and all of these velocities are
reached. The thesis does not state the acceleration or jerk of its generator; the defaults
below are chosen to reproduce those statements (see the comments on
:data:`~.moves.DEFAULT_A_MAX_M_S2` and :data:`~.moves.DEFAULT_J_MAX_M_S3`).

One module per kind: :mod:`~.periodic` (sine, constant), :mod:`~.steps` (multi-step,
double step), :mod:`~.segments` (velocity segments), on the moves of :mod:`~.moves`. Their
parameters as the ``reference`` section of a config: the pydantic kinds of :mod:`~.kinds`,
which build on these modules. Callers import each from its module.

Here a step is a time-optimal rest-to-rest move bounded by v_max, a_max and, optionally,
jerk j_max: a seven-segment S-curve (jerk-limited) or a three-segment trapezoid
(acceleration-limited, ``j_max=None``).
"""
