"""Numba-free constants of the kernel: run status codes and the trace columns.

The codes of features, laws and DOB kinds live with what they name
(:mod:`npmdm_cli.control.features`, :mod:`npmdm_cli.control.laws`,
:mod:`npmdm_cli.control.dob`).
"""

from __future__ import annotations

#: Run status codes returned by the kernel.
STATUS_OK, STATUS_NONFINITE, STATUS_BOUND, STATUS_BAD_CODE, STATUS_BAD_SHAPE = range(5)

#: ``runs.csv`` reason of each status.
STATUS_REASONS: dict[int, str] = {
    STATUS_OK: "",
    STATUS_NONFINITE: "diverged: non-finite state",
    STATUS_BOUND: "diverged: |x1| beyond plant.position_bound_m",
    STATUS_BAD_CODE: "kernel inputs: unknown law, feature, DOB or sign code (no kernel branch)",
    STATUS_BAD_SHAPE: "kernel inputs: a signal or output array shorter than the reference",
}

#: Columns of the kernel's trace array, in order.
TRACE_COLUMNS = (
    "t",
    "r",
    "y",
    "x1",
    "x2",
    "v_hat",
    "u",
    "u_n",
    "u_ad",
    "u_dob",
    "e",
    "x_m1",
    "x_m2",
    "x_m3",
    "x_i",
    "s",
    "r_dot",
    "r_ddot",
)
N_TRACE = len(TRACE_COLUMNS)
