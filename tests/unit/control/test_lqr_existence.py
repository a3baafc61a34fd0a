"""``lqr_solution_certain``: the numpy existence test of the stabilising LQR solution.

Zhou, Doyle & Glover, Thm. 13.7: with ``(A, B)`` stabilisable, ``R > 0`` and ``Q >= 0`` the
Riccati equation has a stabilising solution if and only if the Hamiltonian matrix has no
eigenvalue on the imaginary axis. Checked against :func:`scipy.linalg.solve_continuous_are`
on random systems, among them systems with a mode on the axis (undamped or at zero) that is
unobservable from ``Q`` or uncontrollable, for which no stabilising solution exists.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import linalg

from npmdm_cli.control.design import (
    DesignError,
    design_controller,
    extended_system,
    lqr_solution_certain,
    lqr_weights,
)
from npmdm_cli.models.parameters import TABLE1, TABLE10
from npmdm_cli.models.parameters.table11 import TABLE11_Q_LQR, TABLE11_R_LQR


def _scipy_stabilising(a, b, q, r) -> bool:
    """scipy solves the CARE and ``A - B R^-1 B^T P`` passes lqr_gain's Hurwitz check."""
    try:
        p = linalg.solve_continuous_are(a, b[:, None], q, np.array([[r]]))
    except (np.linalg.LinAlgError, ValueError):
        return False
    poles = np.linalg.eigvals(a - np.outer(b, b @ p) / r)
    return bool(np.all(poles.real < -1e-12 * max(1.0, float(np.max(np.abs(poles))))))


@st.composite
def systems(draw):
    """``(A, b, Q, r, on_axis)``: a random single-input system, and whether it has a mode
    on the imaginary axis that Q does not see or b does not reach (no stabilising solution)."""
    n = draw(st.integers(2, 5))
    scale = 10.0 ** draw(st.floats(-2, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n)) * scale
    b = rng.normal(size=n) * 10.0 ** draw(st.floats(-2, 2))
    rank = draw(st.integers(0, n))
    c = rng.normal(size=(rank, n)) * 10.0 ** draw(st.floats(-2, 2))
    q = c.T @ c
    r = 10.0 ** draw(st.floats(-3, 3))
    kind = draw(st.sampled_from(["random", "undetectable", "uncontrollable"]))
    if kind != "random":
        w = draw(st.sampled_from([0.0, 1.0])) * scale * draw(st.floats(0.1, 10))
        k = 1 if w == 0.0 else 2
        axis = np.zeros((k, k)) if k == 1 else np.array([[0.0, w], [-w, 0.0]])
        a[:k, :k] = axis  # eigenvalues 0 or +-i w
        if kind == "undetectable":  # the mode's eigenvectors [v; 0]: Q must not see them
            a[k:, :k] = 0.0
            q[:k, :] = 0.0
            q[:, :k] = 0.0
        else:  # b does not reach the first k states, nor does the rest of A
            a[:k, k:] = 0.0
            b[:k] = 0.0
    return a, b, q, r, kind != "random"


@settings(max_examples=200, deadline=None)  # 5000 passed once (README)
@given(systems())
def test_existence_agrees_with_scipy(system) -> None:
    a, b, q, r, on_axis = system
    certain = lqr_solution_certain(a, b, q, r)
    if on_axis:  # an eigenvalue of H on the axis: never certain
        assert not certain
    if certain:  # certain: scipy solves it and the closed loop is Hurwitz
        assert _scipy_stabilising(a, b, q, r)
    p_ok = _scipy_stabilising(a, b, q, r)
    if p_ok:  # the converse, away from the axis: scipy's clear successes are certain
        p = linalg.solve_continuous_are(a, b[:, None], q, np.array([[r]]))
        poles = np.linalg.eigvals(a - np.outer(b, b @ p) / r)
        if np.min(-poles.real) > 1e-3 * max(1.0, float(np.max(np.abs(poles)))):
            assert certain


def _design_ok(table, q, r) -> bool:
    try:
        design_controller(table, q, r)
    except DesignError:
        return False
    return True


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("table", [TABLE1, TABLE10], ids=["table1", "table10"])
def test_the_design_models_verdict_is_the_solve(table) -> None:
    """On the design model (Eq. 14) with random diagonal weights, as validate sees it: a
    certain design succeeds; q3 = 0 (the integrator unobservable) is never certain. A few
    q3 > 0 leave a pole within 1e-6 of the spectral radius from the axis (k_I tiny): not
    certain, so validate solves them; Table 11's weights within two decades are all certain."""
    rng = np.random.default_rng(7)
    at, bt, _ = extended_system(table)
    uncertain = 0
    for _ in range(80):
        q = 10 ** rng.uniform([-4, -4, -4], [12, 8, 16])
        q[rng.integers(0, 3)] *= rng.choice([0.0, 1.0])  # now and then a zero weight
        r = 10 ** rng.uniform(-4, 4)
        certain = lqr_solution_certain(at, bt, lqr_weights(q, r), r)
        if q[2] == 0.0:
            assert not certain and not _design_ok(table, q, r)
        elif certain:
            assert _design_ok(table, q, r)
        uncertain += q[2] != 0.0 and not certain
    assert uncertain <= 8
    for _ in range(40):
        q = TABLE11_Q_LQR * 10 ** rng.uniform(-2, 2, size=3)
        r = TABLE11_R_LQR * 10 ** rng.uniform(-2, 2)
        assert lqr_solution_certain(at, bt, lqr_weights(q, r), r) and _design_ok(table, q, r)


def test_not_computable_is_not_certain() -> None:
    """An overflowing Hamiltonian is 'not certain', never an exception."""
    at, bt, _ = extended_system(TABLE1)
    assert not lqr_solution_certain(at, bt * 1e200, np.eye(3), 1e-200)
