"""Tests of npmdm_cli.control.design against Table 11 and Appendix A.1 (Eq. 188-191) of the thesis.

Reference values are copied from the thesis text (``/work/shared/seeds/000_321e3f52c1dceb19.txt``,
Appendix A.1, lines ~2016-2083) as printed, with two transcription errors corrected below:

* ``P[1,2] = P[2,1]`` (0-based) of Eq. (191) is printed ``-6.6931 x 10^8``; it must be
  ``-6.6931 x 10^-8`` (exponent sign). With ``10^8`` the printed P is indefinite (it has an
  eigenvalue of about -6.7e8), which no solution of the Lyapunov equation (44) with Q = I and a
  Hurwitz A_m can be; with ``10^-8`` it is positive definite and agrees with ours to 0.05 %.
* ``k_p`` is printed ``2.0804 x 10^4``; we compute ``2.0835 x 10^4`` (0.15 %: inside the 0.5 %
  tolerance, but the printed value is inconsistent with the thesis's own B_m: see
  :func:`test_kp_printed_is_inconsistent_with_printed_Bm`).

Unless stated otherwise a printed value is matched at ``rtol = 0.5 %`` (the brief's tolerance;
the printed values carry 4-5 significant digits and the thesis's Matlab design differs from ours
by up to 0.2 %), or to half a unit of its last printed digit where that is coarser (only
``P[1,1] = 0.0017``, printed with two significant digits).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from npmdm_cli.control import design as design_mod
from npmdm_cli.control.design import DesignError, design_controller, extended_system
from npmdm_cli.models.parameters import TABLE1, TABLE10
from npmdm_cli.models.parameters.table11 import TABLE11_Q_LQR, TABLE11_R_LQR
from npmdm_cli.models.plant_setup import state_space

RTOL = 5e-3  # 0.5 %, see the module docstring

Q_TABLE11 = np.array([1e8, 1e3, 4e13])  # Eq. (18) / Table 11
R_TABLE11 = 10.0  # Eq. (19) / Table 11

# ---- printed values (Appendix A.1, Eq. 188-191, Table 11), exactly as in the thesis -------------
# Eq. (188): matrices of the ideal system (Table 1).
A_188 = [[0.0, 1.0], [-159.4667, -5.5147]]
B_188 = [[0.0], [3.7333]]
# Eq. (189): matrices of the system for simulations (Table 10).
A_S_189 = [[0.0, 1.0], [-205.8824, -8.8235]]
B_S_189 = [[0.0], [5.2941]]
# Table 11.
K_T11 = [-42.7143, 104.6260]
K_I_T11 = 2.0010e6
K_P_T11 = 2.0804e4  # printed; we compute 2.0835e4 (0.15 %), see the module docstring
POLES_T11 = [-193.42, complex(-101.35, 168.38), complex(-101.35, -168.38)]
# Eq. (190).
A_M_190 = [[0.0, 1.0, 0.0], [-7.7828e4, -396.1186, 7.4704e6], [-1.0, 0.0, 0.0]]
B_M_190 = [0.0, 7.7828e4, 1.0]
B_MF_190 = [[0.0, 0.0, 0.0], [7.7828e4, 396.1186, 1.0], [0.0, 0.0, 0.0]]
# Eq. (191) as printed: the (1,2)/(2,1) entries read -6.6931e8 (transcription error).
P_191_PRINTED = [
    [193.0027, 0.1599, -1.2445e4],
    [0.1599, 0.0017, -6.6931e8],
    [-1.2445e4, -6.6931e8, 1.1946e6],
]
# Correction: -6.6931e8 -> -6.6931e-8 (exponent sign), see the module docstring.
P_191_CORRECTED = [
    [193.0027, 0.1599, -1.2445e4],
    [0.1599, 0.0017, -6.6931e-8],
    [-1.2445e4, -6.6931e-8, 1.1946e6],
]
# Half a unit of the last printed digit of each P entry (only 0.0017 is coarser than 0.5 %).
P_191_HALF_ULP = [
    [0.5e-4, 0.5e-4, 0.5e0],
    [0.5e-4, 0.5e-4, 0.5e-12],
    [0.5e0, 0.5e-12, 0.5e2],
]


@pytest.fixture(scope="module")
def d():
    """The design of Table 11: Table-1 model, Q = diag(1e8, 1e3, 4e13), R = 10, Lyapunov Q = I."""
    return design_controller(TABLE1, Q_TABLE11, R_TABLE11, np.eye(3))


def _close(ours, printed, rtol=RTOL, half_ulp=None):
    """``|ours - printed| <= max(rtol |printed|, half_ulp)`` elementwise; exact where printed is 0."""
    ours = np.asarray(ours, dtype=complex)
    printed = np.asarray(printed, dtype=complex)
    assert ours.shape == printed.shape
    tol = rtol * np.abs(printed)
    if half_ulp is not None:
        tol = np.maximum(tol, np.asarray(half_ulp, dtype=float))
    diff = np.abs(ours - printed)
    assert np.all(diff <= tol), (
        f"\nours={ours}\nprinted={printed}\n|diff|/tol={diff / np.where(tol > 0, tol, 1)}"
    )


# ---- Eq. (188)-(189) ----------------------------------------------------------------------------


def test_table11_weights_in_parameters():
    """parameters.table11.TABLE11_* carry Eq. (18)-(19) exactly."""
    assert TABLE11_Q_LQR == (1e8, 1e3, 4e13)
    assert TABLE11_R_LQR == 10.0


def test_eq188_ideal_system_matrices():
    """A, B, C of Eq. (188) from Table 1 (printed to 4 decimals; rtol 0.5 %, zeros/ones exact)."""
    a, b, f, c = state_space(TABLE1)
    _close(a, A_188)
    _close(b, B_188)
    np.testing.assert_array_equal(c, [[1.0, 0.0]])
    # the friction vector F of Eq. (2a) is [0, 1/m]
    np.testing.assert_allclose(f, [[0.0], [1.0 / 1.875]], rtol=1e-15)
    # printed to 4 decimals, they are in fact good to half a unit of the 4th decimal
    np.testing.assert_allclose(a, A_188, atol=0.5e-4, rtol=0)
    np.testing.assert_allclose(b, B_188, atol=0.5e-4, rtol=0)


def test_eq189_simulation_system_matrices():
    """A_s, B_s of Eq. (189) from Table 10 (printed to 4 decimals)."""
    a, b, _, c = state_space(TABLE10)
    _close(a, A_S_189)
    _close(b, B_S_189)
    np.testing.assert_allclose(a, A_S_189, atol=0.5e-4, rtol=0)
    np.testing.assert_allclose(b, B_S_189, atol=0.5e-4, rtol=0)
    np.testing.assert_array_equal(c, [[1.0, 0.0]])


# ---- Table 11 -----------------------------------------------------------------------------------


def test_table11_k(d):
    """k of Table 11 (Eq. 20): printed [-42.7143, 104.6260]; ours [-42.7143, 104.5458] (0.08 %)."""
    _close(d.k, K_T11)
    # k_1 = -c/(k_m k_r) exactly (see test_structural_identities); the print agrees to 4 decimals
    assert abs(d.k[0] - K_T11[0]) < 0.5e-4


def test_table11_kI(d):
    """k_I of Table 11 (Eq. 21): printed 2.0010e6; ours 2.0000e6 = sqrt(q3/R) (0.05 %)."""
    _close(d.k_I, K_I_T11)


def test_table11_kp(d):
    """k_p of Table 11 (Eq. 24): printed 2.0804e4, ours 2.0835e4.

    0.15 %: within the 0.5 % tolerance. The printed value is a transcription slip, not a design
    difference: see test_kp_printed_is_inconsistent_with_printed_Bm.
    """
    _close(d.k_p, K_P_T11)
    assert d.k_p == pytest.approx(2.0835e4, rel=1e-4)  # our value, to the digits quoted above


def test_kp_printed_is_inconsistent_with_printed_Bm(d):
    """B_m(2) = b k_p (Eq. 43): the printed 7.7828e4 is not b * (printed k_p = 2.0804e4).

    b = 3.7333 (Eq. 188): b * 2.0804e4 = 7.7668e4, 0.21 % below the printed B_m(2). The printed
    B_m(2) instead implies k_p = 7.7828e4 / b = 2.0847e4, within 0.06 % of ours (2.0835e4). So the
    thesis's own Eq. (190) supports our k_p and the printed k_p carries a digit slip.
    """
    b = TABLE1.input_gain
    assert abs(b * K_P_T11 / B_M_190[1] - 1.0) > 1.5e-3  # printed k_p vs printed B_m: 0.21 % apart
    assert abs(B_M_190[1] / b / d.k_p - 1.0) < 1e-3  # printed B_m vs our k_p: 0.06 % apart
    # ours is self-consistent: B_m(2) = b k_p to rounding
    assert d.B_m[1] == pytest.approx(b * d.k_p, rel=1e-14)


def test_table11_poles(d):
    """Poles of Table 11: printed -193.42, -101.35 +- 168.38i; ours -193.25, -101.28 +- 168.46i."""
    ours = sorted(d.poles, key=lambda p: (p.imag, p.real))
    printed = sorted(POLES_T11, key=lambda p: (p.imag, p.real))
    _close(ours, printed)
    # and each part separately (the real part is where the 0.5 % bites first)
    _close([p.real for p in ours], [p.real for p in printed])
    _close([p.imag for p in ours], [p.imag for p in printed])
    assert np.all(d.poles.real < 0)


# ---- Eq. (190) ----------------------------------------------------------------------------------


def test_eq190_Am(d):
    """A_m of Eq. (190) (printed entries within 0.5 %; the printed zeros and +-1 exactly)."""
    _close(d.A_m, A_M_190)


def test_eq190_Bm(d):
    """B_m of Eq. (190): [0, 7.7828e4, 1]; ours [0, 7.7784e4, 1] (0.06 %)."""
    _close(d.B_m, B_M_190)


def test_eq190_Bmf(d):
    """B_mf of Eq. (190): rows 0 and 2 zero, row 1 [7.7828e4, 396.1186, 1]."""
    _close(d.B_mf, B_MF_190)


def test_Am_is_Atilde_minus_Btilde_ktilde(d):
    """A_m = A~ - B~ k~^T (Eq. 42), computed here, equal bit for bit."""
    np.testing.assert_array_equal(d.A_m, d.A_tilde - np.outer(d.B_tilde, d.k_tilde))


def test_Bmf_is_Btilde_Kftilde(d):
    """B_mf = B~ K~_f (Eq. 67), equal bit for bit; B_m = B~ k_p + R~ (Eq. 43)."""
    np.testing.assert_array_equal(d.B_mf, np.outer(d.B_tilde, d.K_f_tilde))
    np.testing.assert_array_equal(d.B_m, d.B_tilde * d.k_p + d.R_tilde)


def test_gains_relations_eq11_26_31(d):
    """k~ = [k + k_p C, -k_I] (Eq. 11), K_f = [c, d, m]/(k_m k_r) (Eq. 26), K~_f (Eq. 31)."""
    np.testing.assert_allclose(d.k_tilde, [d.k[0] + d.k_p, d.k[1], -d.k_I], rtol=1e-14)
    g = TABLE1.motor_constant_N_per_A * TABLE1.resistance_coefficient
    np.testing.assert_allclose(d.K_f, np.array([299.0, 10.34, 1.875]) / g, rtol=1e-15)
    np.testing.assert_allclose(
        d.K_f_tilde, [d.k_p + d.k[0] + d.K_f[0], d.k[1] + d.K_f[1], d.K_f[2]], rtol=1e-14
    )


def test_kp_gives_unit_dc_gain(d):
    """k_p (Eq. 24) makes C (A - B k~[:2])^-1 B k_p = -1, i.e. y = r at steady state (Eq. 23)."""
    a, b, _, c = state_space(TABLE1)
    dc = float((c @ np.linalg.solve(a - b @ d.k_tilde[None, :2], b))[0, 0])
    assert -dc * d.k_p == pytest.approx(1.0, rel=1e-13)


# ---- Eq. (191) and the Lyapunov equation (44) ---------------------------------------------------


def test_eq191_printed_P_is_not_positive_definite():
    """The printed P (with -6.6931e8) has a negative eigenvalue (about -6.69e8): a transcription error."""
    eig = np.linalg.eigvalsh(np.array(P_191_PRINTED))
    assert eig.min() < -6e8


def test_eq191_corrected_P_is_positive_definite(d):
    """With -6.6931e-8 the printed P is positive definite, and so is ours."""
    assert np.linalg.eigvalsh(np.array(P_191_CORRECTED)).min() > 0
    np.testing.assert_array_equal(d.P, d.P.T)
    assert np.linalg.eigvalsh(d.P).min() > 0


def test_eq191_P_against_corrected(d):
    """P of Eq. (191), corrected, within 0.5 % (P[1,1] = 0.0017 to half a unit: ours 0.001668)."""
    _close(d.P, P_191_CORRECTED, half_ulp=P_191_HALF_ULP)
    # the corrected entry itself: ours -6.6964e-8 vs -6.6931e-8 (0.05 %)
    assert d.P[1, 2] == pytest.approx(-6.6931e-8, rel=RTOL)


def test_P_solves_lyapunov_eq44(d):
    """A_m^T P + P A_m + Q = 0 (Eq. 44, Q = I): residual below 1e-9 of the terms' scale."""
    lhs = d.A_m.T @ d.P + d.P @ d.A_m
    scale = np.linalg.norm(d.A_m.T @ d.P)  # ~1e13: the residual is a cancellation of such terms
    resid = np.linalg.norm(lhs + np.eye(3))
    assert resid <= 1e-9 * scale
    # and with absolute numbers: the identity is reproduced to better than 1e-3 per entry
    np.testing.assert_allclose(lhs, -np.eye(3), atol=1e-3)


def test_lyapunov_q_default_is_identity(d):
    """``lyapunov_q=None`` means Q = I (the thesis's Eq. 191 'Q')."""
    d2 = design_controller(TABLE1, Q_TABLE11, R_TABLE11)
    np.testing.assert_allclose(d2.P, d.P, rtol=1e-12)
    assert d2.PB == pytest.approx(d.P @ d.B_tilde)


# ---- structural identities (exact for every diagonal Q with q3 > 0) --------------------------------


def test_structural_identities(d):
    """Consequences of Eq. (20)-(24) for this plant, exact up to rounding.

    * k_1 = -c/(k_m k_r): Eq. (24) gives b k_p = c/m + b k~_1 (unit DC gain), so
      k_1 = k~_1 - k_p = -c/(m b) (printed -42.7143 = -299/7).
    * B_m(2) = -A_m(2,1) (both are b k_p); the thesis prints 7.7828e4 for both.
    * k_I = sqrt(q3/R) (Kalman's return-difference equality at s = 0 for the integrator state);
      Table 11's 2.0010e6 is 0.05 % above sqrt(4e13/10) = 2e6.
    """
    assert d.k[0] == pytest.approx(-299.0 / 7.0, rel=1e-12)
    assert d.B_m[1] == pytest.approx(-d.A_m[1, 0], rel=1e-12)
    assert A_M_190[1][0] == -B_M_190[1]  # the thesis's print shows the same identity
    assert d.k_I == pytest.approx(np.sqrt(4e13 / 10.0), rel=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    lq1=st.floats(-1, 10),
    lq2=st.floats(-1, 6),
    lq3=st.floats(0, 14),
    lr=st.floats(-2, 2),
    table=st.sampled_from([TABLE1, TABLE10]),
)
def test_structural_identities_hold_for_any_weights(lq1, lq2, lq3, lr, table):
    """The identities of test_structural_identities for random diagonal Q (q3 >= 1) and R."""
    q = np.array([10.0**lq1, 10.0**lq2, 10.0**lq3])
    r = 10.0**lr
    dd = design_controller(table, q, r)
    g = table.motor_constant_N_per_A * table.resistance_coefficient
    assert dd.k[0] == pytest.approx(-table.stiffness_N_per_m / g, rel=1e-6, abs=1e-9)
    assert dd.k_I == pytest.approx(np.sqrt(q[2] / r), rel=1e-6)
    assert dd.B_m[1] == pytest.approx(-dd.A_m[1, 0], rel=1e-9)
    assert np.all(dd.poles.real < 0)
    assert np.linalg.eigvalsh(dd.P).min() > 0


# ---- DesignError --------------------------------------------------------------------------------


def test_controllability_determinant_is_b_cubed():
    """det S~ (Eq. 15) = b^3 for A~, B~ of Eq. (14): with b = k_m k_r / m > 0 (every
    PlantParameters has m, k_m, k_r > 0) the model is always controllable, so the
    'uncontrollable' DesignError cannot be reached from a valid parameter set."""
    for p in (TABLE1, TABLE10):
        at, bt, _ = extended_system(p)
        s = np.column_stack([bt, at @ bt, at @ at @ bt])
        assert np.linalg.det(s) == pytest.approx(p.input_gain**3, rel=1e-12)


def test_uncontrollable_branch_raises(monkeypatch):
    """The uncontrollable branch, reached by patching extended_system to give B~ = 0."""
    real = design_mod.extended_system

    def no_input(p):
        at, bt, rt = real(p)
        return at, np.zeros_like(bt), rt

    monkeypatch.setattr(design_mod, "extended_system", no_input)
    with pytest.raises(DesignError, match="not controllable"):
        design_controller(TABLE1, Q_TABLE11, R_TABLE11)


@pytest.mark.parametrize("r", [0.0, -1.0, float("nan")])
def test_nonpositive_R_raises(r):
    with pytest.raises(DesignError, match="R_lqr"):
        design_controller(TABLE1, Q_TABLE11, r)


@pytest.mark.parametrize(
    "q",
    [
        np.array([-1e3, 1e3, 1e3]),  # a negative diagonal entry
        np.array([-1e8, 1e3, 4e13]),  # negative, above the relative tolerance (1e-12 * 4e13)
        np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),  # symmetric, eig -1
        np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),  # not symmetric
    ],
)
def test_non_psd_or_asymmetric_Q_raises(q):
    with pytest.raises(DesignError, match="positive semi-definite"):
        design_controller(TABLE1, q, R_TABLE11)


def test_negative_diagonal_weight_raises_whatever_the_scale():
    """Q given as 3 values is diagonal: its eigenvalues are the values, exactly; -1 is not >= 0."""
    with pytest.raises(DesignError, match="positive semi-definite"):
        design_controller(TABLE1, np.array([-1.0, 1e3, 4e13]), R_TABLE11)


@pytest.mark.parametrize("q", [np.ones(2), np.ones((2, 2)), np.ones(4)])
def test_wrong_Q_shape_raises(q):
    with pytest.raises(DesignError, match="3 values or a 3x3"):
        design_controller(TABLE1, q, R_TABLE11)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("q", [np.zeros(3), np.array([1e8, 1e3, 0.0])])
def test_zero_integrator_weight_leaves_pole_at_zero(q):
    """q3 = 0 (e.g. Q = 0): x_I is unobservable in the cost, so the LQR keeps A~'s integrator
    eigenvalue at 0 (k_I = sqrt(q3/R) = 0) and A_m is not Hurwitz. For these two Q the computed
    pole is exactly 0.0 and the Hurwitz check raises."""
    with pytest.raises(DesignError, match="not Hurwitz"):
        design_controller(TABLE1, q, R_TABLE11)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_zero_integrator_weight_always_raises():
    """Every Q with q3 = 0 must raise: the pole at 0 is structural, its computed sign is noise."""
    rng = np.random.default_rng(0)
    passed = []
    for _ in range(20):
        q = np.array([10 ** rng.uniform(-2, 10), 10 ** rng.uniform(-2, 6), 0.0])
        r = 10 ** rng.uniform(-3, 3)
        try:
            dd = design_controller(TABLE1, q, r)
        except DesignError:
            continue
        passed.append((q, r, dd.k_I, dd.poles.real.max()))
    assert not passed, f"{len(passed)}/20 designs with q3 = 0 passed, e.g. {passed[0]}"


def _same_design(a, b) -> bool:
    """Every field of two designs bit for bit equal (arrays: dtype, shape and bytes)."""
    import dataclasses

    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
                return False
        elif x != y:
            return False
    return True


def test_cached_design_is_the_uncached_design_and_misses_on_other_inputs():
    """The memo returns the uncached design bit for bit; any differing input misses it."""
    from npmdm_cli.control.design import _design_from_key, cached_design

    _design_from_key.cache_clear()
    q, r, lq = np.array(TABLE11_Q_LQR), TABLE11_R_LQR, np.eye(3)
    plain = design_controller(TABLE1, q, r, lq)
    first = cached_design(TABLE1, q, r, lq)
    second = cached_design(TABLE1, q.copy(), float(r), lq.copy())
    assert _same_design(first, plain) and _same_design(second, plain)
    info = _design_from_key.cache_info()
    assert (info.hits, info.misses) == (1, 1)
    second.k_tilde[:] = 0.0  # a caller's in-place change does not reach the cache
    assert _same_design(cached_design(TABLE1, q, r, lq), plain)

    q2 = q.copy()
    q2[0] = np.nextafter(q2[0], np.inf)  # one ulp
    heavier = TABLE1.model_copy(update={"mass_kg": TABLE1.mass_kg * 1.01})
    variants = [
        (TABLE10, q, r, lq),
        (heavier, q, r, lq),
        (TABLE1, q2, r, lq),
        (TABLE1, q, r * 2.0, lq),
        (TABLE1, q, r, 2.0 * lq),
        (TABLE1, q, r, None),
    ]
    misses = _design_from_key.cache_info().misses
    for args in variants:
        assert _same_design(cached_design(*args), design_controller(*args))
    assert _design_from_key.cache_info().misses == misses + len(variants)
    with pytest.raises(DesignError):  # an impossible design raises every time
        cached_design(TABLE1, q, -1.0, lq)
    with pytest.raises(DesignError):
        cached_design(TABLE1, q, -1.0, lq)
