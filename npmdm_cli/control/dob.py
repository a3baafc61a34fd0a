"""Disturbance-observer kinds: names, kernel codes and their discrete filters.

==========  ====  ========================================================================
kind        code  observer
==========  ====  ========================================================================
none        0     no DOB: ``u_dob = 0``
classical   1     Section 1.4.7, Eq. (32)-(34): ``d_hat = Q (P_n^-1 y - u)`` with the
                  low-pass ``Q`` of Eq. (33), Tustin-discretised; one output ``u_dob``
snr         2     the simple noise-reduction DOB of the outlook (Ch. 6, Fig. 59, our
                  reconstruction, :func:`~npmdm_cli.models.estimators.snr_dob_ss`): outputs
                  ``[u_dob, y_hat]``, and the controller gets ``y_hat`` instead of ``y``
==========  ====  ========================================================================

The kernel reads the code (never the filter's shape); an unknown code ends the run with
``STATUS_BAD_CODE`` before its first sample. The nominal model ``P_n`` of Eq. (32) is
:class:`DobNominalConfig` (``dob.nominal``).
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from npmdm_cli.models.estimators import (
    DiscreteFilter,
    classical_dob_ss,
    discretise,
    discretise_snr_dob,
    snr_dob_ss,
)
from npmdm_cli.models.parameters import PARAMETER_SETS, ParameterSetName, PlantParameters, Strict

#: DOB kind as written in configs -> kernel code.
DOB_KINDS: dict[str, int] = {"none": 0, "classical": 1, "snr": 2}
DOB_NONE, DOB_CLASSICAL, DOB_SNR = DOB_KINDS.values()

#: Cut-off of the placeholder filter that gives ``kind: none`` the classical DOB's shapes.
_PLACEHOLDER_CUTOFF_RAD_S = 1000.0


def dob_filter(
    kind: str, nominal: PlantParameters, cutoff_rad_s: float, ts: float
) -> DiscreteFilter:
    """The discrete DOB of ``kind`` (inputs ``[y, u]``) for the design model ``nominal``.

    ``none`` gets an unused classical filter so that every run has filters of the same
    shapes (runs are batched by shape).
    """
    if kind == "classical":
        return discretise(classical_dob_ss(nominal, cutoff_rad_s), ts, "bilinear")
    if kind == "snr":  # 10 states, outputs [u_dob, y_hat]: y_hat feeds the controller
        return discretise_snr_dob(snr_dob_ss(nominal, cutoff_rad_s), ts)
    if kind == "none":
        return discretise(classical_dob_ss(nominal, _PLACEHOLDER_CUTOFF_RAD_S), ts, "bilinear")
    raise ValueError(f"unknown DOB kind {kind!r}; choose from {sorted(DOB_KINDS)}")


def rest_gains(f: DiscreteFilter) -> np.ndarray:
    """The DOB's states at rest per unit input, ``(I - A)^-1 B`` (``(n, 2)``, C order).

    At rest on constant inputs ``[y0, u0]`` the states are ``z = (I - A)^-1 B [y0, u0]``;
    :func:`npmdm_cli.engine.start.initial_state` starts the DOB there (numpy's solve, once
    per filter, so the kernel compiles no linear solver).
    """
    a = np.asarray(f.A, dtype=np.float64)
    b = np.asarray(f.B, dtype=np.float64)
    return np.ascontiguousarray(np.linalg.solve(np.eye(a.shape[0]) - a, b))


Scale = Annotated[float, Field(gt=0, le=1e3)]


class DobNominalConfig(Strict):
    """The DOB's nominal model P_n of Eq. (32): a parameter set (default: the design
    model) whose mass, damping, stiffness and input gain ``k_m k_r`` the scales multiply."""

    parameters: ParameterSetName | None = None
    mass_scale: Scale = 1.0
    damping_scale: Annotated[float, Field(ge=0, le=1e3)] = 1.0
    stiffness_scale: Scale = 1.0
    gain_scale: Scale = 1.0

    def resolve(self, design: PlantParameters) -> PlantParameters:
        """P_n's parameters; ``design`` itself (the same object) when nothing is changed."""
        base = PARAMETER_SETS[self.parameters] if self.parameters is not None else design
        scales = (self.mass_scale, self.damping_scale, self.stiffness_scale, self.gain_scale)
        if all(s == 1.0 for s in scales):
            return base
        return base.model_copy(
            update={
                "mass_kg": base.mass_kg * self.mass_scale,
                "damping_N_s_per_m": base.damping_N_s_per_m * self.damping_scale,
                "stiffness_N_per_m": base.stiffness_N_per_m * self.stiffness_scale,
                "motor_constant_N_per_A": base.motor_constant_N_per_A * self.gain_scale,
            }
        )
