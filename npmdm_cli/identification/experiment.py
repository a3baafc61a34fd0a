"""Design and simulation of the friction-identification experiment.

:func:`force_headroom` says how much friction the saturated actuator can overcome in both
directions over the stroke (it sets where the stroke can lie); :func:`simulate_log` runs a
config's identification experiment and returns the log a test bench would record; and
:func:`identify_config` fits the Stribeck curve to it with the simulated plant's known
``k_m k_r`` and ``d``.
"""

from __future__ import annotations

import numpy as np

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.identification.segments import SegmentOptions, SteadyForces, steady_forces
from npmdm_cli.identification.stribeck import FrictionFit, fit_stribeck
from npmdm_cli.models.reach import actuator_range_N, holding_force_N
from npmdm_cli.study.simulation import prepare, run

__all__ = ["force_headroom", "identify_config", "simulate_log"]


def force_headroom(cfg: ExperimentConfig) -> float:
    """Largest friction force [N] the loop can overcome in both directions over the stroke.

    With ``u`` saturated to ``[u_min, u_max]`` (Section 1.4.1) the available force is
    ``k_m k_r u``; at position ``z`` holding the stage takes ``c z - F_ext`` of it (Eq. 1).
    Moving up needs ``k_m k_r u_max - (c z - F_ext) >= F_r``, moving down
    ``(c z - F_ext) - k_m k_r u_min >= F_r``; the headroom is the smaller of the two at the
    worse end of the stroke. The force budget is the one :mod:`npmdm_cli.models.reach`
    computes and the config checks at validation
    (:func:`~npmdm_cli.config.references.reference_problem`).

    Parameters
    ----------
    cfg : ExperimentConfig
        A config whose reference is ``velocity_segments``.

    Returns
    -------
    float
        Headroom [N]; compare it with the expected static friction ``F_s``.
    """
    ref = cfg.reference
    if ref.kind != "velocity_segments":
        raise ValueError(f"reference.kind is {ref.kind!r}, not 'velocity_segments'")
    p, f_ext = cfg.plant.resolved(), cfg.plant.external_force_N
    low, high = actuator_range_N(p, cfg.plant.saturation)
    lo, hi = ref.stroke_m
    up = high - holding_force_N(p, f_ext, hi)
    down = holding_force_N(p, f_ext, lo) - low
    return float(min(up, down))


def simulate_log(cfg: ExperimentConfig, controller: int = 0, noise_seed: int = 0) -> dict:
    """Simulate ``cfg`` with its ``controller``-th controller and return the log's signals.

    Returns
    -------
    dict
        ``t, r, y, x1, u`` as numpy arrays (SI units), every sample.
    """
    out = run(prepare(cfg, cfg.controllers[controller], noise_seed), trace_every=1)
    if out.status != 0:
        raise RuntimeError(f"identification run failed: {out.reason}")
    return {k: out.traces[k] for k in ("t", "r", "y", "x1", "u")}


def identify_config(
    cfg: ExperimentConfig,
    noise_seed: int = 0,
    options: SegmentOptions | None = None,
    fit_stiffness: bool = True,
) -> tuple[FrictionFit, SteadyForces]:
    """Simulate ``cfg``'s identification run and fit Eq. (3) to it.

    The estimator is told the simulated plant's ``k_m k_r``, its damping ``d`` (subtracted)
    and its sign (``plant.sign``, ``plant.k_atg``); the stiffness is fitted unless
    ``fit_stiffness`` is False.
    """
    log = simulate_log(cfg, noise_seed=noise_seed)
    p = cfg.plant.resolved()
    forces = steady_forces(
        log["t"], log["y"], log["u"], r=log["r"],
        force_gain_N=p.motor_constant_N_per_A * p.resistance_coefficient,
        stiffness_N_per_m=None if fit_stiffness else p.stiffness_N_per_m,
        damping_N_s_per_m=p.damping_N_s_per_m, options=options,
    )  # fmt: skip
    used = forces.used
    fit = fit_stribeck(
        np.asarray(used["velocity_m_s"]), np.asarray(used["force_N"]),
        sign=cfg.plant.sign, k_atg=cfg.plant.k_atg,
    )  # fmt: skip
    return fit, forces
