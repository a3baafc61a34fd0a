"""Least-squares fit of the Stribeck friction of Eq. (3) to steady-state forces.

Model of one window's force (:mod:`npmdm_cli.identification.segments`)::

    F(v) = [F_c + (F_s - F_c) exp(-|v / v_s|^delta)] sgn(v) + F_v v + F_0

Eq. (3) with ``sigma`` written ``F_v`` (viscous), plus a constant offset ``F_0`` (a
weight-compensation error; identifiable because the log has both directions). ``sgn`` is
the exact sign or the plant's ``(2/pi) atan(k_atg v)`` of Section 1.4.2, whichever the
data was made with. The fit is :func:`scipy.optimize.least_squares` (trust-region
reflective, bounds ``F_c, F_s >= 0``, ``v_s, delta > 0``) from the best point of a
``(v_s, delta)`` grid; the covariance is ``s^2 (J^T J)^-1`` with ``s^2 = RSS / (N - p)`` and the
95 % intervals use Student's t with ``N - p`` degrees of freedom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats
from scipy.optimize import least_squares

__all__ = ["PARAMETERS", "FrictionFit", "fit_stribeck", "overlay", "stribeck_model"]

#: Fitted parameters, in order: name, unit, the config key of :class:`StribeckFriction`.
PARAMETERS: tuple[tuple[str, str, str | None], ...] = (
    ("F_c", "N", "coulomb_N"),
    ("F_s", "N", "static_N"),
    ("v_s", "m/s", "stribeck_velocity_m_per_s"),
    ("delta", "-", "shape_factor"),
    ("F_v", "N s/m", "viscous_N_s_per_m"),
    ("F_0", "N", None),
)
_LOWER = np.array([0.0, 0.0, 1e-12, 1e-3, -np.inf, -np.inf])
_UPPER = np.array([np.inf, np.inf, 1e3, 20.0, np.inf, np.inf])


def _sign(v: np.ndarray, sign: str, k_atg: float) -> np.ndarray:
    return np.sign(v) if sign == "exact" else (2.0 / math.pi) * np.arctan(k_atg * v)


def stribeck_model(
    p: np.ndarray, v: np.ndarray, sign: str = "exact", k_atg: float = 100.0
) -> np.ndarray:
    """Force of Eq. (3) plus offset at velocities ``v`` for ``p = (F_c, F_s, v_s, delta, F_v, F_0)``.

    Same formula as :func:`npmdm_cli.models.friction.stribeck_force`, vectorised.
    """
    fc, fs, vs, delta, fv, f0 = p
    g = np.exp(-(np.abs(v / vs) ** delta))
    return (fc + (fs - fc) * g) * _sign(v, sign, k_atg) + fv * v + f0


@dataclass(frozen=True)
class FrictionFit:
    """The identified parameters with their uncertainty and the quality of the fit.

    Attributes
    ----------
    estimate, stderr, ci_low, ci_high : numpy.ndarray
        Per parameter of :data:`PARAMETERS`: value, standard error and 95 % interval.
    residual_rms_N : float
        ``sqrt(RSS / N)`` of the window forces.
    r2 : float
        ``1 - RSS / TSS`` of the forces (both directions; dominated by the sign).
    r2_shape : float
        The same on the sign-folded forces ``sgn(v) (F - F_0)``: how much of the
        speed-dependence the static curve explains.
    n_points, dof : int
        Windows used and ``N - p``.
    sign : str
        ``"exact"`` or ``"atan"``; ``k_atg`` its slope.
    """

    estimate: np.ndarray
    stderr: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    residual_rms_N: float
    r2: float
    r2_shape: float
    n_points: int
    dof: int
    sign: str = "exact"
    k_atg: float = 100.0
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    force: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)

    def value(self, name: str) -> float:
        """Estimate of parameter ``name`` (``"F_c"``, ``"v_s"``, ...)."""
        return float(self.estimate[[p[0] for p in PARAMETERS].index(name)])

    def table(self) -> list[dict[str, object]]:
        """One dict per parameter: name, unit, estimate, stderr, ci95_low, ci95_high."""
        return [
            {"parameter": name, "unit": unit, "estimate": float(e), "stderr": float(s),
             "ci95_low": float(lo), "ci95_high": float(hi)}
            for (name, unit, _), e, s, lo, hi in zip(
                PARAMETERS, self.estimate, self.stderr, self.ci_low, self.ci_high, strict=True
            )
        ]  # fmt: skip

    def predict(self, v: np.ndarray) -> np.ndarray:
        """Fitted force at velocities ``v`` [N]."""
        return stribeck_model(self.estimate, np.asarray(v, float), self.sign, self.k_atg)


def _start(v: np.ndarray, f: np.ndarray, sgn: np.ndarray) -> np.ndarray:
    """Start of the nonlinear fit: the best point of a (v_s, delta) grid (variable projection).

    For fixed ``(v_s, delta)`` Eq. (3) is linear in ``(F_c, F_s, F_v, F_0)``; each grid
    point gets its linear least-squares solution (batched normal equations, column-scaled).
    ``v_s`` spans a tenth of the lowest speed to 1000x the highest (at most 100 m/s),
    ``delta`` 0.05-5, both log-spaced, 41 x 41 points.
    """
    speed = np.abs(v)
    vs, delta = np.meshgrid(
        np.geomspace(speed.min() / 10.0, min(speed.max() * 1e3, 100.0), 41),
        np.geomspace(0.05, 5.0, 41),
        indexing="ij",
    )
    vs, delta = vs.ravel(), delta.ravel()
    g = np.exp(-(np.abs(v[None, :] / vs[:, None]) ** delta[:, None]))
    cols = [sgn * (1.0 - g), sgn * g, np.broadcast_to(v, g.shape), np.ones_like(g)]
    a = np.stack(cols, axis=2)  # (grid, N, 4)
    scale = np.sqrt(np.sum(a * a, axis=1, keepdims=True)) + 1e-300
    a = a / scale
    ata = np.einsum("gni,gnj->gij", a, a) + 1e-12 * np.eye(4)
    coef = np.linalg.solve(ata, np.einsum("gni,n->gi", a, f)[..., None])[..., 0]
    rss = np.sum((np.einsum("gni,gi->gn", a, coef) - f) ** 2, axis=1)
    k = int(np.argmin(rss))
    c = coef[k] / scale[k, 0]
    return np.array([c[0], c[1], vs[k], delta[k], c[2], c[3]])


def fit_stribeck(
    velocity_m_s: np.ndarray,
    force_N: np.ndarray,
    sign: str = "exact",
    k_atg: float = 100.0,
) -> FrictionFit:
    """Fit Eq. (3) plus an offset to steady-state forces, with 95 % confidence intervals.

    Parameters
    ----------
    velocity_m_s, force_N : numpy.ndarray
        One velocity [m/s] and force [N] per window (both directions).
    sign : {"exact", "atan"}, optional
        The sign in Eq. (3): exact, or ``(2/pi) atan(k_atg v)`` (Section 1.4.2).
    k_atg : float, optional
        Slope of the atan sign.

    Returns
    -------
    FrictionFit

    Raises
    ------
    ValueError
        With fewer windows than parameters + 1, or velocities of one sign only.

    Notes
    -----
    Start: for fixed ``(v_s, delta)`` the model is linear in ``(F_c, F_s, F_v, F_0)``, so a
    grid over ``(v_s, delta)`` with a linear least-squares solve at each point (variable
    projection) gives the start of the full nonlinear fit. ``(J^T J)`` is inverted by pseudo-inverse: a parameter the data
    cannot determine gets a huge, not a missing, interval.
    """
    v = np.asarray(velocity_m_s, dtype=float)
    f = np.asarray(force_N, dtype=float)
    p = len(PARAMETERS)
    if v.size < p + 1:
        raise ValueError(
            f"{v.size} steady windows: the {p} parameters of Eq. (3) + offset need at least "
            f"{p + 1} (more speed levels, longer dwell)"
        )
    if not (np.any(v > 0) and np.any(v < 0)):
        raise ValueError("the windows run in one direction only; the fit needs both")

    sgn = _sign(v, sign, k_atg)

    def resid(x: np.ndarray) -> np.ndarray:
        return stribeck_model(x, v, sign, k_atg) - f

    def jac(x: np.ndarray) -> np.ndarray:  # analytic derivatives of Eq. (3) + offset
        fc, fs, vs, delta = x[:4]
        w = np.abs(v / vs) ** delta
        g = np.exp(-w)
        with np.errstate(divide="ignore"):
            log_ratio = np.where(v != 0, np.log(np.abs(v / vs)), 0.0)
        dg_dvs, dg_ddelta = g * w * delta / vs, -g * w * log_ratio
        return np.column_stack([sgn * (1 - g), sgn * g, (fs - fc) * sgn * dg_dvs,
                                (fs - fc) * sgn * dg_ddelta, v, np.ones_like(v)])  # fmt: skip

    x0 = np.clip(_start(v, f, sgn), _LOWER + 1e-12, _UPPER - 1e-12)
    best = least_squares(resid, x0, jac=jac, bounds=(_LOWER, _UPPER), x_scale="jac",
                         xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=1000)  # fmt: skip
    rss = float(2.0 * best.cost)
    dof = v.size - p
    s2 = rss / dof
    cov = s2 * np.linalg.pinv(best.jac.T @ best.jac)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    q = float(stats.t.ppf(0.975, dof))
    x = best.x
    folded = np.sign(v) * (f - x[5])
    tss_shape = float(np.sum((folded - folded.mean()) ** 2))
    tss = float(np.sum((f - f.mean()) ** 2))
    return FrictionFit(
        estimate=x, stderr=se, ci_low=x - q * se, ci_high=x + q * se,
        residual_rms_N=math.sqrt(rss / v.size),
        r2=1.0 - rss / tss if tss > 0 else math.nan,
        r2_shape=1.0 - rss / tss_shape if tss_shape > 0 else math.nan,
        n_points=int(v.size), dof=dof, sign=sign, k_atg=k_atg, velocity=v, force=f,
    )  # fmt: skip


def overlay(fit: FrictionFit, damping_subtracted: bool = True) -> dict[str, float]:
    """Dotted config keys and the identified values (``--set`` or a YAML overlay).

    ``plant.friction.*`` is the identified plant (to simulate it), ``design.friction.*``
    the ``v_s`` and ``delta`` that the friction features of new MRAC and DFMRAC use
    (Eq. 46-47; a controller without its own ``stribeck_velocity_m_per_s`` or
    ``shape_factor`` takes the design model's). ``F_v`` is clipped at 0 (the config
    forbids a negative viscous coefficient); with ``damping_subtracted=False`` it holds
    ``sigma + d`` and is left out.
    """
    out: dict[str, float] = {}
    for (name, _, key), value in zip(PARAMETERS, fit.estimate, strict=True):
        if key is None or (name == "F_v" and not damping_subtracted):
            continue
        out[f"plant.friction.{key}"] = max(float(value), 0.0)
    out["design.friction.stribeck_velocity_m_per_s"] = fit.value("v_s")
    out["design.friction.shape_factor"] = fit.value("delta")
    return out
