"""Friction identification: the experiment of thesis Chapter 6's outlook and its estimator.

The thesis (Section 1.4.2, Appendix A.1) only *guesses* the Stribeck parameters of Eq. (3)
and asks, in Chapter 6, for "identification techniques to obtain the real parameters of
the friction model" and to "validate if the Stribeck friction model considered for this
system is suitable or not". This package answers both from a log of constant-velocity
segments (:func:`npmdm_cli.models.references.segments.velocity_segments`):

* :mod:`~npmdm_cli.identification.segments` finds the constant-velocity windows of a log
  and their steady-state friction force (Eq. 1 with ``z_ddot = 0``);
* :mod:`~npmdm_cli.identification.stribeck` fits Eq. (3) to those forces with
  :func:`scipy.optimize.least_squares` and gives confidence intervals, the residual RMS
  and R^2 (how well a static Stribeck curve fits), and the overlay of identified values;
* :mod:`~npmdm_cli.identification.experiment` simulates a config's identification run.
"""
