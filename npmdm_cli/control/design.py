"""Controller design from the nominal model (Sections 1.4.4-1.4.7, 2.2, Appendix A.1).

Everything here is computed from the configuration (nominal parameters, ``Q_lqr``,
``R_lqr``, Lyapunov ``Q``); nothing is copied from the thesis. Tests compare the results
with Table 11 and Appendix A.1 (corrected, see ``tests/test_design.py``).
:func:`cached_design` memoizes :func:`design_controller` on its numeric inputs: every run
of a sweep that shares a design model and weights shares one CARE and Lyapunov solve.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant_setup import state_space


class DesignError(ValueError):
    """The requested design is impossible (uncontrollable, not Hurwitz, ...)."""


@dataclass(frozen=True)
class Design:
    """Result of :func:`design_controller`; arrays are 1-D or 2-D numpy arrays."""

    A_tilde: np.ndarray  #: Eq. (14), integrator-extended system matrix
    B_tilde: np.ndarray  #: Eq. (14), shape (3,)
    R_tilde: np.ndarray  #: Eq. (10), shape (3,)
    k_tilde: np.ndarray  #: Eq. (17), LQR gain of the extended system
    k: np.ndarray  #: Eq. (20)
    k_I: float  #: Eq. (21)
    k_p: float  #: Eq. (24)
    K_f: np.ndarray  #: Eq. (26), feed-forward gain on [r, r_dot, r_ddot]
    K_f_tilde: np.ndarray  #: Eq. (31)
    A_m: np.ndarray  #: Eq. (42)
    B_m: np.ndarray  #: Eq. (43), shape (3,)
    B_mf: np.ndarray  #: Eq. (67), shape (3, 3)
    P: np.ndarray  #: Eq. (44)
    poles: np.ndarray  #: eigenvalues of A_m (Eq. 13)

    @property
    def PB(self) -> np.ndarray:
        """``P B_tilde``: the adaptive laws' ``s = e^T P B_tilde`` (Eq. 62, 104)."""
        return self.P @ self.B_tilde

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly view (the keys of ``npmdm design --json``)."""
        poles = [[float(p.real), float(p.imag)] for p in self.poles]
        return {
            "k": self.k.tolist(),
            "k_I": float(self.k_I),
            "k_p": float(self.k_p),
            "k_tilde": self.k_tilde.tolist(),
            "poles": poles,
            "A_m": self.A_m.tolist(),
            "B_m": self.B_m.tolist(),
            "B_mf": self.B_mf.tolist(),
            "P": self.P.tolist(),
            "K_f": self.K_f.tolist(),
            "K_f_tilde": self.K_f_tilde.tolist(),
        }


def extended_system(p: PlantParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A_tilde, B_tilde, R_tilde`` of Eq. (10)/(14): the plant plus ``x_I = int e``."""
    a, b, _, c = state_space(p)
    at = np.zeros((3, 3))
    at[:2, :2] = a
    at[2, :2] = -c[0]
    bt = np.array([0.0, b[1, 0], 0.0])
    rt = np.array([0.0, 0.0, 1.0])
    return at, bt, rt


def lqr_weights(q_lqr: np.ndarray, r_lqr: float) -> np.ndarray:
    """The LQR state weight ``Q`` of Eq. (18) as a 3x3 matrix, after checking it and ``R`` (Eq. 19).

    Raises
    ------
    DesignError
        If ``Q`` is not a symmetric positive semi-definite 3-vector or 3x3 matrix, or
        ``R <= 0``.
    """
    q = np.asarray(q_lqr, dtype=float)
    if q.ndim == 1 and np.any(q < 0):
        raise DesignError("Q_lqr must be symmetric positive semi-definite (negative diagonal)")
    q = np.diag(q) if q.ndim == 1 else q
    if q.shape != (3, 3):
        raise DesignError(f"Q_lqr must be 3 values or a 3x3 matrix, got shape {q.shape}")
    if not np.allclose(q, q.T) or np.min(np.linalg.eigvalsh(q)) < -1e-12 * max(
        1.0, np.abs(q).max()
    ):
        raise DesignError("Q_lqr must be symmetric positive semi-definite")
    if not r_lqr > 0:
        raise DesignError(f"R_lqr must be > 0, got {r_lqr}")
    return q


def check_controllable(at: np.ndarray, bt: np.ndarray) -> None:
    """Raise :class:`DesignError` unless ``(A~, B~)`` of Eq. (14) is controllable (Eq. 15)."""
    if not (np.all(np.isfinite(at)) and np.all(np.isfinite(bt))):
        raise DesignError("the design model's matrices (Eq. 14) are not finite")
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            ctrb = np.column_stack([bt, at @ bt, at @ at @ bt])  # Eq. (15)
            rank = np.linalg.matrix_rank(ctrb)
    except np.linalg.LinAlgError as exc:
        raise DesignError(f"controllability matrix (Eq. 15) is degenerate: {exc}") from exc
    if rank < 3:
        raise DesignError("the integrator-extended system (Eq. 14) is not controllable (Eq. 15)")


#: Relative distance from the imaginary axis (to ``max(1, spectral radius)``) that every
#: eigenvalue of the Hamiltonian matrix must keep for :func:`lqr_solution_certain`: far
#: above the error of an unstructured eigenvalue solve of a double eigenvalue on the axis
#: (about ``sqrt(eps)``, 1.5e-8) and 10^6 times the Hurwitz margin of :func:`lqr_gain`.
HAMILTONIAN_RTOL = 1e-6


def lqr_solution_certain(at: np.ndarray, bt: np.ndarray, q: np.ndarray, r_lqr: float) -> bool:
    """Whether the LQR of Eq. (16-17) certainly has a stabilising solution, by numpy alone.

    For ``(A~, B~)`` controllable (Eq. 15, :func:`check_controllable`), ``R > 0`` and
    ``Q >= 0`` (:func:`lqr_weights`), the Riccati equation has a stabilising solution
    ``P_lqr`` (``A_m = A~ - B~ k~^T`` of Eq. 42 Hurwitz) if and only if the Hamiltonian
    matrix ``H = [[A~, -B~ R^-1 B~^T], [-Q, -A~^T]]`` has no eigenvalue on the imaginary
    axis (Zhou, Doyle & Glover, *Robust and Optimal Control*, 1996, Thm. 13.7 and
    Cor. 13.8; Kucera 1972); the poles of ``A_m`` are then the eigenvalues of ``H`` in the
    left half-plane. True only with a clear margin: every eigenvalue at least
    :data:`HAMILTONIAN_RTOL` ``* max(1, max |lambda|)`` from the axis. False means
    "not certain" (on or near the axis, or not computable), never "no solution": the
    caller then solves (:func:`lqr_gain`), whose verdict and message decide.

    The caller has run :func:`lqr_weights` and :func:`check_controllable` (their
    :class:`DesignError` comes first, as in :func:`design_controller`).
    """
    b2 = np.asarray(bt, dtype=float).reshape(-1, 1)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        h = np.block([[at, -(b2 @ b2.T) / r_lqr], [-q, -at.T]])
    if not np.all(np.isfinite(h)):
        return False
    try:
        lam = np.linalg.eigvals(h)
    except np.linalg.LinAlgError:  # the QR iteration did not converge
        return False
    margin = HAMILTONIAN_RTOL * max(1.0, float(np.max(np.abs(lam))))
    return bool(np.all(np.abs(lam.real) > margin))


def lqr_gain(
    at: np.ndarray, bt: np.ndarray, q: np.ndarray, r_lqr: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``k_tilde = R^-1 B~^T P_lqr`` (Eq. 16-17), ``A_m = A~ - B~ k~^T`` (Eq. 42), its poles.

    ``P_lqr`` from :func:`scipy.linalg.solve_continuous_are`. Raises :class:`DesignError`
    if the Riccati equation has no stabilising solution or ``A_m`` is not Hurwitz.
    """
    # on use (~0.2 s): validate decides by lqr_solution_certain (numpy) where it can
    from scipy import linalg

    b2 = bt[:, None]
    try:
        p_lqr = linalg.solve_continuous_are(at, b2, q, np.array([[r_lqr]]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise DesignError(f"LQR (Eq. 16-17) has no stabilising solution: {exc}") from exc
    k_tilde = (b2.T @ p_lqr).ravel() / r_lqr
    a_m = at - np.outer(bt, k_tilde)
    poles = np.linalg.eigvals(a_m)
    margin = 1e-12 * max(1.0, float(np.max(np.abs(poles))))  # a structural 0 computes as ~1e-21
    if not np.all(poles.real < -margin):
        raise DesignError(f"closed loop A_m (Eq. 42) is not Hurwitz: poles {poles}")
    return k_tilde, a_m, poles


def nominal_gains(
    nominal: PlantParameters, k_tilde: np.ndarray
) -> tuple[float, np.ndarray, float, np.ndarray, np.ndarray]:
    """``k_p`` (Eq. 24), ``k`` (Eq. 20), ``k_I`` (Eq. 21), ``K_f`` (Eq. 26) and ``K~_f`` (Eq. 31).

    ``k_p = -1 / (C (A - B k~[:2])^-1 B)``, ``k = k~[:2] - k_p C``, ``k_I = -k~[2]``,
    ``K_f = [c, d, m] / (k_m k_r)`` and ``K~_f = [k_p, 0, 0] + [k, 0] + K_f``.
    """
    a, b, _, c = state_space(nominal)
    a_cl = a - b @ k_tilde[None, :2]
    k_p = -1.0 / float((c @ np.linalg.solve(a_cl, b))[0, 0])
    k = k_tilde[:2] - k_p * c[0]
    k_i = -float(k_tilde[2])
    g = nominal.motor_constant_N_per_A * nominal.resistance_coefficient
    k_f = np.array([nominal.stiffness_N_per_m, nominal.damping_N_s_per_m, nominal.mass_kg]) / g
    k_f_tilde = np.array([k_p, 0.0, 0.0]) + np.array([k[0], k[1], 0.0]) + k_f
    return k_p, k, k_i, k_f, k_f_tilde


def design_controller(
    nominal: PlantParameters,
    q_lqr: np.ndarray,
    r_lqr: float,
    lyapunov_q: np.ndarray | None = None,
) -> Design:
    """Design the PI-SFC, feed-forward and reference model from the nominal model.

    Parameters
    ----------
    nominal
        Design model (Table 1 by default).
    q_lqr
        LQR state weight, Eq. (18): a 3-vector (diagonal) or a 3x3 matrix, ``Q >= 0``.
    r_lqr
        LQR input weight, Eq. (19), ``R > 0``.
    lyapunov_q
        ``Q`` of the Lyapunov equation (44); the thesis uses the identity.

    Returns
    -------
    Design

    Raises
    ------
    DesignError
        If the extended system is not controllable (Eq. 15), the Riccati equation has no
        stabilising solution, or the closed loop ``A_m`` is not Hurwitz.

    Notes
    -----
    ``k_tilde = R^-1 B~^T P_lqr`` (Eq. 17) from :func:`scipy.linalg.solve_continuous_are`;
    ``k = k~[:2] - k_p C`` (Eq. 20), ``k_I = -k~[2]`` (Eq. 21),
    ``k_p = -1 / (C (A - B k~[:2])^-1 B)`` (Eq. 24); ``K_f = [c, d, m] / (k_m k_r)`` (Eq. 26),
    ``K~_f = [k_p, 0, 0] + [k, 0] + K_f`` (Eq. 31); ``A_m = A~ - B~ k~^T`` (Eq. 42),
    ``B_m = B~ k_p + R~`` (Eq. 43), ``B_mf = B~ K~_f`` (Eq. 67); ``P`` solves
    ``A_m^T P + P A_m + Q = 0`` (Eq. 44) via :func:`scipy.linalg.solve_continuous_lyapunov`.
    """
    at, bt, rt = extended_system(nominal)
    q = lqr_weights(q_lqr, r_lqr)
    check_controllable(at, bt)
    k_tilde, a_m, poles = lqr_gain(at, bt, q, r_lqr)
    k_p, k, k_i, k_f, k_f_tilde = nominal_gains(nominal, k_tilde)
    b_m = bt * k_p + rt
    b_mf = np.outer(bt, k_f_tilde)
    lq = np.eye(3) if lyapunov_q is None else np.asarray(lyapunov_q, dtype=float)
    from scipy import linalg  # imported by lqr_gain above: a dict look-up here

    p_lyap = linalg.solve_continuous_lyapunov(a_m.T, -lq)
    p_lyap = 0.5 * (p_lyap + p_lyap.T)
    return Design(
        A_tilde=at,
        B_tilde=bt,
        R_tilde=rt,
        k_tilde=k_tilde,
        k=k,
        k_I=k_i,
        k_p=k_p,
        K_f=k_f,
        K_f_tilde=k_f_tilde,
        A_m=a_m,
        B_m=b_m,
        B_mf=b_mf,
        P=p_lyap,
        poles=poles,
    )


#: Designs kept by :func:`cached_design` (a sweep rarely has more than a few design models).
DESIGN_CACHE_SIZE = 64


def design_key(
    nominal: PlantParameters,
    q_lqr: np.ndarray,
    r_lqr: float,
    lyapunov_q: np.ndarray | None = None,
) -> tuple:
    """A hashable key holding every number :func:`design_controller` reads, exactly.

    The nominal model as its JSON (shortest round-trip floats), the weights as their shapes
    and raw float64 bytes: two keys are equal only if the inputs are bit for bit equal.
    """
    q = np.ascontiguousarray(q_lqr, dtype=float)
    lq = None if lyapunov_q is None else np.ascontiguousarray(lyapunov_q, dtype=float)
    return (
        nominal.model_dump_json(),
        q.shape,
        q.tobytes(),
        float(r_lqr),
        None if lq is None else (lq.shape, lq.tobytes()),
    )


@functools.lru_cache(maxsize=DESIGN_CACHE_SIZE)
def _design_from_key(key: tuple) -> Design:
    """:func:`design_controller` of the inputs rebuilt from ``key`` (so the cached value
    depends on the key alone). A :class:`DesignError` is raised, not cached."""
    nominal_json, q_shape, q_bytes, r_lqr, lq = key
    nominal = PlantParameters.model_validate_json(nominal_json)
    q = np.frombuffer(q_bytes, dtype=float).reshape(q_shape)
    lyap = None if lq is None else np.frombuffer(lq[1], dtype=float).reshape(lq[0])
    return design_controller(nominal, q, r_lqr, lyap)


def cached_design(
    nominal: PlantParameters,
    q_lqr: np.ndarray,
    r_lqr: float,
    lyapunov_q: np.ndarray | None = None,
) -> Design:
    """:func:`design_controller`, memoized on :func:`design_key` of its inputs.

    Returns a copy of the cached design (its arrays copied), so that a caller changing an
    array in place cannot alter another run's design. ``_design_from_key.cache_info()``
    counts the hits and misses.
    """
    d = _design_from_key(design_key(nominal, q_lqr, r_lqr, lyapunov_q))
    return dataclasses.replace(
        d,
        **{
            f.name: np.array(getattr(d, f.name), copy=True)
            for f in dataclasses.fields(d)
            if isinstance(getattr(d, f.name), np.ndarray)
        },
    )
