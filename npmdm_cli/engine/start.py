"""The loop's state at ``t = 0`` and the DOB's rest, computed once before the first sample.

:func:`initial_state` builds the :class:`~npmdm_cli.engine.inputs.State` that
:func:`npmdm_cli.engine.loop.advance` carries from one sample (and one chunk) to the next.
It is plain numpy, run once per run before the compiled loop: numba compiles only the loop
(the start was about a seventh of the kernel's compile and takes microseconds to run).
"""

from __future__ import annotations

import numpy as np

from npmdm_cli.control import dob as D
from npmdm_cli.engine.inputs import Inputs, State
from npmdm_cli.models.extended_plant import N_EXT_STATE, X_POS2

__all__ = ["dob_code_ok", "initial_state"]


def _dob_at_rest(gm: np.ndarray, c: np.ndarray, d: np.ndarray, y0: float, z: np.ndarray) -> None:
    """Set the DOB states ``z`` to rest at ``y = y0`` and the ``u`` that zeroes ``u_dob``.

    ``z = (I - A)^-1 B [y0, u0]`` (``gm = (I - A)^-1 B``, computed with the filter) with
    ``u0`` from output 0's DC gains (``u0 = P_n(0)^-1 y0`` for the SNR-DOB), so ``y_hat``
    starts at ``y0`` rather than at 0. Scalar by scalar, in the order the loop's arithmetic
    had when it was compiled, so the start is the same to the bit.
    """
    n = gm.shape[0]
    gy = float(d[0, 0])
    gu = float(d[0, 1])
    for j in range(n):
        gy += float(c[0, j]) * float(gm[j, 0])
        gu += float(c[0, j]) * float(gm[j, 1])
    u0 = -gy * y0 / gu if gu != 0.0 else 0.0
    for j in range(n):
        z[j] = float(gm[j, 0]) * y0 + float(gm[j, 1]) * u0


def dob_code_ok(run: np.void, dob_c: np.ndarray) -> bool:
    """True if the run's DOB code has a kernel branch (and the SNR-DOB its second output)."""
    dob = int(run["dob"])
    return dob in (D.DOB_NONE, D.DOB_CLASSICAL) or (dob == D.DOB_SNR and dob_c.shape[0] > 1)


def initial_state(inp: Inputs) -> State:
    """The loop's :class:`~npmdm_cli.engine.inputs.State` at ``t = 0``.

    The stage at rest on ``plant.x0``, the differentiators at rest on ``x0`` and ``r[0]``
    (``inp.signals`` of the first chunk), the DOB at rest on ``x0`` (else a ``2.7e5 x0`` kick
    on the first sample), ``x_m = [x0, 0, 0]``, the weights ``w0`` and their history.
    Arrays of the types the compiled loop was compiled for (C order, float64 and int64).
    """
    run, plant = inp.run, inp.plant
    r = inp.signals.r
    dob_a, _, dob_c, dob_d = inp.filters.dob
    w0 = inp.law.w0
    nf = inp.law.features.shape[0]
    x1 = float(plant.x0[0])
    v1 = float(plant.x0[1])
    x = np.zeros(N_EXT_STATE)
    x[0] = x[X_POS2] = x1
    x[1] = x[X_POS2 + 1] = v1
    zv = np.zeros(2)
    zv[0] = x1
    zr = np.zeros(2)
    if r.shape[0] > 0:
        zr[0] = r[0]
    zd = np.zeros(dob_a.shape[0])
    if int(run["dob"]) != D.DOB_NONE and dob_code_ok(run, dob_c) and x1 != 0.0:
        _dob_at_rest(inp.filters.dob_rest, dob_c, dob_d, x1, zd)
    xm = np.zeros(3)
    xm[0] = x1
    w = np.array(w0, dtype=np.float64)  # a copy: the loop updates it
    nbuf = max(int(run["delay_samples"]), 1)
    hist = np.zeros((nbuf, nf))
    if w0.shape[0] >= nf:
        hist[:, :] = w0[:nf]
    ubuf = np.zeros(max(int(run["u_delay"]), 1))
    ybuf = np.full(max(int(run["y_delay"]), 1), x1)
    scalars = np.zeros(3)
    scalars[2] = x1  # the sensor's last reading (scenario dropout)
    counts = np.zeros(2, dtype=np.int64)
    pp, pe = plant.pp.copy(), plant.pe.copy()
    work = (np.zeros(nf), np.zeros(nf), np.zeros(zd.shape[0]))
    return State(x, zv, zr, zd, xm, w, hist, ubuf, ybuf, pp, pe, scalars, counts, *work)
