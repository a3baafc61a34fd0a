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
``STATUS_BAD_CODE`` before its first sample.
"""

from __future__ import annotations

import numpy as np

from npmdm_cli.models.estimators import (
    DiscreteFilter,
    classical_dob_ss,
    discretise,
    discretise_snr_dob,
    snr_dob_ss,
)
from npmdm_cli.models.parameters import PlantParameters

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
