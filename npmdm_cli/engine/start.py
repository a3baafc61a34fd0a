"""The loop's state at ``t = 0`` and the DOB's rest, computed once before the first sample.

:func:`initial_state` builds the :class:`~npmdm_cli.engine.inputs.State` that
:func:`npmdm_cli.engine.loop.advance` carries from one sample (and one chunk) to the next.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from npmdm_cli.util.jit import compile_kernel_functions

compile_kernel_functions(
    njit(cache=True, error_model="numpy", inline="always")
)  # the same compilation as the loop's (the first call's choice holds)

from npmdm_cli.control import dob as D  # noqa: E402  (after the kernel functions compile)
from npmdm_cli.engine.inputs import State  # noqa: E402
from npmdm_cli.models.extended_plant import N_EXT_STATE, X_POS2  # noqa: E402

__all__ = ["dob_code_ok", "initial_state"]


@njit(cache=True, error_model="numpy")
def _dob_at_rest(a, b, c, d, y0, z):
    """Set the DOB states ``z`` to rest at ``y = y0`` and the ``u`` that zeroes ``u_dob``.

    ``z = (I - A)^-1 B [y0, u0]`` with ``u0`` from output 0's DC gains (``u0 = P_n(0)^-1 y0``
    for the SNR-DOB), so ``y_hat`` starts at ``y0`` rather than at 0.
    """
    n = a.shape[0]
    gm = np.linalg.solve(np.eye(n) - a, np.ascontiguousarray(b))
    gy = d[0, 0]
    gu = d[0, 1]
    for j in range(n):
        gy += c[0, j] * gm[j, 0]
        gu += c[0, j] * gm[j, 1]
    u0 = -gy * y0 / gu if gu != 0.0 else 0.0
    for j in range(n):
        z[j] = gm[j, 0] * y0 + gm[j, 1] * u0


@njit(cache=True, error_model="numpy")
def dob_code_ok(run, dob_c):
    """True if the run's DOB code has a kernel branch (and the SNR-DOB its second output)."""
    dob = run.dob
    return dob == D.DOB_NONE or dob == D.DOB_CLASSICAL or (dob == D.DOB_SNR and dob_c.shape[0] > 1)


@njit(cache=True, error_model="numpy")
def initial_state(inp):
    """The loop's :class:`~npmdm_cli.engine.inputs.State` at ``t = 0``.

    The stage at rest on ``plant.x0``, the differentiators at rest on ``x0`` and ``r[0]``
    (``inp.signals`` of the first chunk), the DOB at rest on ``x0`` (else a ``2.7e5 x0`` kick
    on the first sample), ``x_m = [x0, 0, 0]``, the weights ``w0`` and their history.
    """
    run, plant = inp.run, inp.plant
    r = inp.signals.r
    dob_a, dob_b, dob_c, dob_d = inp.filters.dob
    w0 = inp.law.w0
    nf = inp.law.features.shape[0]
    x0 = plant.x0
    x = np.zeros(N_EXT_STATE)
    x[0] = x0[0]
    x[1] = x0[1]
    x[X_POS2] = x0[0]
    x[X_POS2 + 1] = x0[1]
    zv = np.zeros(2)
    zv[0] = x0[0]
    zr = np.zeros(2)
    if r.shape[0] > 0:
        zr[0] = r[0]
    zd = np.zeros(dob_a.shape[0])
    if run.dob != D.DOB_NONE and dob_code_ok(run, dob_c) and x0[0] != 0.0:
        _dob_at_rest(dob_a, dob_b, dob_c, dob_d, x0[0], zd)
    xm = np.zeros(3)
    xm[0] = x0[0]
    w = w0.copy()
    nbuf = max(run.delay_samples, 1)
    hist = np.zeros((nbuf, nf))
    if w0.shape[0] >= nf:
        for j in range(nbuf):  # element by element: a slice copy compiles a shape check
            for i in range(nf):
                hist[j, i] = w0[i]
    ubuf = np.zeros(max(run.u_delay, 1))
    ybuf = np.full(max(run.y_delay, 1), x0[0])
    scalars = np.zeros(3)
    scalars[2] = x0[0]  # the sensor's last reading (scenario dropout)
    counts = np.zeros(2, dtype=np.int64)
    return State(
        x, zv, zr, zd, xm, w, hist, ubuf, ybuf, plant.pp.copy(), plant.pe.copy(), scalars, counts
    )
