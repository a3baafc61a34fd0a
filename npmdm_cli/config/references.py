"""Whether the plant can follow the ``reference`` section: an experiment-level check.

The kinds of the section and their signals are :mod:`npmdm_cli.models.references.kinds`;
the checks here read the rest of the experiment (``plant``, ``sample_time_s``,
``duration_s``).
"""

from __future__ import annotations

import math
from typing import Any

from npmdm_cli.models.reach import actuator_range_N, holding_force_N, sine_force_swing_N
from npmdm_cli.models.references.kinds import SineReference, StepReference


def reference_speed(ref: Any) -> float:
    """Largest |r_dot| (m/s): ``2 pi f A`` of a sine, ``v_max`` of a step profile, else 0."""
    if isinstance(ref, SineReference):
        return 2.0 * math.pi * ref.frequency_hz * ref.amplitude_m
    return float(ref.v_max_m_s) if isinstance(ref, StepReference) else 0.0


def reference_problem(cfg: Any) -> str | None:
    """Why the plant cannot follow ``cfg.reference`` (a config error), or ``None``.

    A sine at or above Nyquist; a step reference with a limit law (``scaling``) whose last
    move ends after ``duration_s``; a rest or turning point beyond ``plant.position_bound_m``;
    a force of the linear part of Eq. (1), ``c r + d r_dot + m r_ddot - F_ext`` (for a sine
    ``c offset +- A |c - m w^2 + j d w|``, else ``c r`` at every rest), outside the
    actuator's ``k_m k_r [u_min, u_max]`` (Section 1.4.1; Table 10: -3.6 to 6.75 N).
    """
    ref, plant = cfg.reference, cfg.plant
    nyquist_hz = 0.5 / cfg.sample_time_s
    if isinstance(ref, SineReference) and ref.frequency_hz >= nyquist_hz:
        return (
            f"reference.frequency_hz: {ref.frequency_hz:g} Hz is at or above the Nyquist "
            f"frequency {nyquist_hz:g} Hz of sample_time_s {cfg.sample_time_s:g} s"
        )
    if isinstance(ref, StepReference) and "scaling" in ref.model_fields_set:
        moves, _ = ref.spec().schedule()
        t0, _, _, last = moves[-1]
        if t0 + last.duration > cfg.duration_s:
            return (
                f"reference: its last move ends at {t0 + last.duration:.4g} s, after duration_s "
                f"{cfg.duration_s:g} s (slower limits of reference.scaling need a longer run)"
            )
    key, positions = ref.extremes()
    far = max(positions, key=abs)
    if abs(far) > plant.position_bound_m:
        return (
            f"reference.{key}: reaches {far:g} m, beyond plant.position_bound_m "
            f"{plant.position_bound_m:g} m (positions are in metres: 1 mm is 1.0e-3)"
        )
    p, f_ext = plant.resolved(), plant.external_force_N
    low, high = actuator_range_N(p, plant.saturation)
    forces = [holding_force_N(p, f_ext, x) for x in positions]
    if isinstance(ref, SineReference):
        swing = sine_force_swing_N(p, ref.amplitude_m, ref.frequency_hz)
        centre = holding_force_N(p, f_ext, ref.offset_m)
        forces = [centre - swing, centre + swing]
    if min(forces) < low or max(forces) > high:
        worst = min(forces) if min(forces) < low else max(forces)
        return (
            f"reference.{key}: needs {worst:.3g} N from the actuator, beyond its reach "
            f"[{low:.3g}, {high:.3g}] N (k_m k_r times plant.saturation)"
        )
    return None
