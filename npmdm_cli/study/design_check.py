"""The design check of ``npmdm validate``: the verdict of the full design, by numpy where certain.

:func:`~npmdm_cli.study.experiment.build_runs` checks every distinct design of a config
(Section 1.4.4: ``Q``/``R`` of Eq. 18-19, controllability Eq. 15, a stabilising solution of
the Riccati equation Eq. 16-17 and a Hurwitz ``A_m`` Eq. 42). Solving it needs
:mod:`scipy.linalg`, whose import is about 0.2 s of CPU, a third of a ``validate``.
The check needs less than the solve:

* ``Q``, ``R`` and controllability are numpy already
  (:func:`~npmdm_cli.control.design.lqr_weights`,
  :func:`~npmdm_cli.control.design.check_controllable`, the same calls in the same order as
  :func:`~npmdm_cli.control.design.design_controller`, so the same errors);
* the stabilising Riccati solution exists, and makes ``A_m`` Hurwitz, if and only if the
  Hamiltonian matrix has no eigenvalue on the imaginary axis (Zhou, Doyle & Glover,
  Thm. 13.7): :func:`~npmdm_cli.control.design.lqr_solution_certain`, an eigenvalue solve
  of a 6x6 matrix, with a margin of 1e-6 of the spectral radius;
* the rest cannot fail once ``A_m`` is Hurwitz: the Lyapunov equation (44) with the
  config's positive diagonal ``Q`` has a unique solution ``P > 0``, and ``k_p`` of
  Eq. (24) is finite since ``det(sI - A_m) = s^3 - a22 s^2 - a21 s - g k3`` (``a21``,
  ``a22`` the second row of ``A - B k~[:2]``) has positive coefficients, so
  ``A - B k~[:2]`` is invertible and ``C (A - B k~[:2])^-1 B = g / a21 != 0``.

A design that is not *certain* by that test (an eigenvalue on or near the axis: a zero
integrator weight, say) is solved by :func:`~npmdm_cli.study.designs.make_design`, so that
a design validate rejects is rejected with the message of the solve, word for word, and a
near-boundary design gets the solver's verdict. The run always solves with scipy
(unchanged); nothing here is a solver.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from npmdm_cli.control.design import (
    check_controllable,
    extended_system,
    lqr_solution_certain,
    lqr_weights,
)
from npmdm_cli.study.designs import design_inputs, make_design

if TYPE_CHECKING:
    from npmdm_cli.config.schema import ExperimentConfig

__all__ = ["check_design"]


def check_design(cfg: ExperimentConfig) -> None:
    """Raise :class:`~npmdm_cli.control.design.DesignError` if :func:`make_design` of ``cfg`` would.

    Without the solve (nor scipy) when the existence of the stabilising LQR solution is
    certain (see the module docstring); otherwise by the solve itself.
    """
    nominal, q_lqr, r_lqr, _ = design_inputs(cfg)
    at, bt, _ = extended_system(nominal)
    q = lqr_weights(q_lqr, r_lqr)  # raises as design_controller does, in the same order
    check_controllable(at, bt)
    if not lqr_solution_certain(at, bt, q, r_lqr):
        make_design(cfg)  # the solver decides, and names the reason
