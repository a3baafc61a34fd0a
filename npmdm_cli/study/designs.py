"""A run's designs from its config: the nominal design and the controller's observer.

Numba-free and without scipy.signal unless an observer is on, so that ``npmdm validate``
and ``npmdm design`` check every design without loading the engine; the simulation
(:mod:`npmdm_cli.study.simulation`) uses the same two functions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.control.design import Design, DesignError, cached_design

if TYPE_CHECKING:
    from npmdm_cli.config.schema import ExperimentConfig
    from npmdm_cli.control.laws import ControllerConfig
    from npmdm_cli.control.observer import ObserverDesign
    from npmdm_cli.models.parameters import PlantParameters

__all__ = ["design_inputs", "make_design", "observer_design"]


def design_inputs(
    cfg: ExperimentConfig,
) -> tuple[PlantParameters, np.ndarray, float, np.ndarray]:
    """The arguments of :func:`~npmdm_cli.control.design.design_controller` for ``cfg``:
    the resolved design model, ``Q_lqr`` (Eq. 18), ``R_lqr`` (Eq. 19) and the Lyapunov ``Q``
    of Eq. (44)."""
    d = cfg.design
    return d.resolved(), np.array(d.q_lqr), d.r_lqr, np.diag(np.array(d.lyapunov_q))


def make_design(cfg: ExperimentConfig) -> Design:
    """The design of Section 1.4.4 (Eq. 14-44) for this config's design model and weights.

    Memoized on its numeric inputs (:func:`npmdm_cli.control.design.cached_design`).
    """
    return cached_design(*design_inputs(cfg))


def observer_design(
    cfg: ExperimentConfig, ctrl: ControllerConfig, design: Design
) -> ObserverDesign | None:
    """The controller's observer (:mod:`npmdm_cli.control.observer`), None when off.

    Raises :class:`~npmdm_cli.control.design.DesignError` naming the controller.
    """
    obs = ctrl.observer_settings()
    if obs is None:
        return None
    from npmdm_cli.control.observer import design_observer  # scipy.signal: only when on

    try:
        return design_observer(
            design, cfg.sample_time_s, cfg.feedforward, obs.v, obs.q0, obs.r0, obs.feedback
        )
    except DesignError as exc:
        raise DesignError(f"controller {ctrl.label!r}: {exc}") from None
