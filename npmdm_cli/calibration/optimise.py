"""Optimisers (scipy.optimize) and identifiability at the optimum.

Both optimisers work in unit coordinates ``z`` in [0, 1]^n (each parameter mapped linearly
or log-linearly between its bounds, :func:`~npmdm_cli.calibration.plans.to_values`), so
that a finite-difference step and a singular value mean the same for every parameter.

* ``least_squares`` (trust-region reflective, Branch et al. 1999, as in
  :func:`scipy.optimize.least_squares`), multi-start: the first start at the parameters'
  ``initial`` values, the others from a seeded Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube`).
  The budget is shared between the starts.
* ``differential_evolution`` (Storn and Price 1997, :func:`scipy.optimize.differential_evolution`)
  with ``maxiter`` set from the budget and no polishing.

The evaluation budget is enforced by the evaluator (``BudgetExhausted``), which keeps the
best point seen, whichever optimiser stopped.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import differential_evolution, least_squares
from scipy.stats import qmc

from npmdm_cli.calibration.objective import BudgetExhausted, Evaluator
from npmdm_cli.calibration.plans import initial_values, to_unit, to_values


def starts(ev: Evaluator) -> np.ndarray:
    """Start points (unit coordinates): the initial values, then a Latin hypercube."""
    cfg = ev.cfg
    first = to_unit(cfg, initial_values(cfg))[None, :]
    k = cfg.optimiser.starts - 1
    if k <= 0:
        return first
    lhs = qmc.LatinHypercube(d=len(cfg.parameters), seed=cfg.optimiser.seed).random(k)
    return np.vstack([first, lhs])


def _least_squares(fun, z0: np.ndarray, opt, max_nfev: int | None = None, workers=None):
    """``least_squares`` in unit coordinates with the optimiser's step and tolerance.

    ``tolerance`` is its ftol, xtol and gtol alike; ``max_nfev`` None: scipy's default.
    ``workers``: scipy's map-like for the finite-difference Jacobian (scipy >= 1.16), here
    :func:`batch_map`, so the Jacobian's columns are one batch of runs; scipy still chooses
    the points (its relative step and bound handling), so the fit is the same as without it.
    """
    return least_squares(
        fun,
        z0,
        bounds=(0.0, 1.0),
        method="trf",
        diff_step=opt.fd_step,
        ftol=opt.tolerance,
        xtol=opt.tolerance,
        gtol=opt.tolerance,
        max_nfev=max_nfev,
        workers=workers,
    )


def batch_map(ev: Evaluator, count: bool = True):
    """A map-like ``workers(fun, points)`` for scipy's finite differences: the residuals at
    every point of one Jacobian, simulated as one batch (:meth:`Evaluator.evaluate_many`).

    ``fun`` is scipy's wrapper of the residuals; the points are evaluated directly, which
    gives the same vectors.
    """
    cfg = ev.cfg

    def workers(fun, points) -> list[np.ndarray]:
        values = [to_values(cfg, np.asarray(z, dtype=float)) for z in points]
        return [res for _, res in ev.evaluate_many(values, count=count)]

    return workers


def run_least_squares(ev: Evaluator) -> None:
    """Multi-start ``least_squares`` on the residual vector within the budget."""
    opt = ev.cfg.optimiser
    total = opt.max_evaluations
    z0s = starts(ev)
    for i, z0 in enumerate(z0s):
        left = total - ev.n_evals
        if left <= 0:
            break
        ev.budget = ev.n_evals + max(1, left // (len(z0s) - i))
        try:
            _least_squares(ev.residuals, z0, opt, workers=batch_map(ev))
        except BudgetExhausted:
            continue
    ev.budget = total


def run_differential_evolution(ev: Evaluator) -> None:
    """``differential_evolution`` on the objective, ``maxiter`` from the budget."""
    opt = ev.cfg.optimiser
    n = len(ev.cfg.parameters)
    pop = opt.popsize * n
    ev.budget = opt.max_evaluations
    try:
        differential_evolution(
            ev.objective,
            bounds=[(0.0, 1.0)] * n,
            popsize=opt.popsize,
            maxiter=max(1, opt.max_evaluations // pop),
            tol=opt.tolerance,
            seed=opt.seed,
            polish=False,
            init="latinhypercube",
            x0=to_unit(ev.cfg, initial_values(ev.cfg)),
        )
    except BudgetExhausted:
        pass


def optimise(ev: Evaluator) -> None:
    """Run the configured optimiser; the result is ``ev.best`` and ``ev.history``."""
    if ev.cfg.optimiser.method == "least_squares":
        run_least_squares(ev)
    else:
        run_differential_evolution(ev)


def jacobian(ev: Evaluator, values: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Residuals and forward-difference Jacobian in unit coordinates (step ``fd_step``,
    taken backwards at the upper bound); these evaluations do not count in the history."""
    cfg = ev.cfg
    z = to_unit(cfg, values)
    h = cfg.optimiser.fd_step
    steps, points = [], [to_values(cfg, z)]
    for j in range(len(z)):
        step = h if z[j] + h <= 1.0 else -h
        zj = z.copy()
        zj[j] += step
        steps.append(step)
        points.append(to_values(cfg, zj))
    res = [r for _, r in ev.evaluate_many(points, count=False)]  # one batch of runs
    r0 = res[0]
    cols = [(r - r0) / step for r, step in zip(res[1:], steps, strict=True)]
    return r0, np.column_stack(cols)


def identifiability(ev: Evaluator, values: dict[str, float]) -> dict:
    """Singular values of the scaled Jacobian and the asymptotic spread of each parameter.

    The covariance in unit coordinates is ``s^2 (J^T J)^+`` with ``s^2 = |r|^2 / (m - n)``
    (Gauss-Newton approximation); ``std_log10`` (log scale) or ``std`` (linear) converts
    its diagonal to the parameter's own scale. A singular value near zero means that a
    combination of parameters (its right singular vector) is not determined by the cells.
    """
    cfg = ev.cfg
    names = list(cfg.parameters)
    out: dict = {"coordinates": "unit (each parameter 0..1 between its bounds)"}
    if cfg.identifiability.jacobian:
        r0, J = jacobian(ev, values)
        _, s, vt = np.linalg.svd(J, full_matrices=False)
        m, n = J.shape
        s2 = float(r0 @ r0) / max(1, m - n)
        cov = s2 * np.linalg.pinv(J.T @ J)
        spread = {}
        for j, (k, p) in enumerate(cfg.parameters.items()):
            sd = float(np.sqrt(max(cov[j, j], 0.0)))
            lo, hi = p.bounds
            if p.scale == "log":
                spread[k] = {"std_unit": sd, "std_log10": sd * float(np.log10(hi / lo))}
            else:
                spread[k] = {"std_unit": sd, "std": sd * (hi - lo)}
        out.update(
            fd_step=cfg.optimiser.fd_step,
            singular_values=[float(x) for x in s],
            condition_number=float(s[0] / s[-1]) if s[-1] > 0 else float("inf"),
            right_singular_vectors=[dict(zip(names, map(float, v), strict=True)) for v in vt],
            sensitivity={k: float(np.linalg.norm(J[:, j])) for j, k in enumerate(names)},
            spread=spread,
        )
    k = cfg.identifiability.profile_points
    if k:
        z = to_unit(cfg, values)
        refit = cfg.identifiability.profile_refit and len(names) > 1
        profiles = {}
        for j, name in enumerate(names):
            pts = []
            for t in np.linspace(0.0, 1.0, k):
                zj = z.copy()
                zj[j] = t
                vals = to_values(cfg, zj)
                e, r = ev.evaluate(vals, count=False)
                pts.append([vals[name], e.objective, *([_refit(ev, zj, j, r)] if refit else [])])
            profiles[name] = pts
        out["profiles"] = profiles
        out["profile_columns"] = ["value", "objective (others at the optimum)"] + (
            ["objective (others re-fitted)"] if refit else []
        )
    return out


def _refit(ev: Evaluator, z: np.ndarray, j: int, r0: np.ndarray) -> float:
    """The objective with coordinate ``j`` held at ``z[j]`` and the others re-fitted.

    ``least_squares`` (trust-region reflective) from ``z``, the slice point, with the
    optimiser's step and tolerance and at most ``identifiability.profile_budget``
    evaluations, none of which enter the history. Its accepted steps only lower the cost,
    so the result is at most the slice's objective ``r0 @ r0``: a profile (Venzon and
    Moolgavkar 1988; Raue et al. 2009), which shows an identifiable parameter even where
    the others compensate it along a slice, and the reverse.
    """
    cfg = ev.cfg
    others = np.delete(np.arange(z.size), j)

    def residuals(zo: np.ndarray) -> np.ndarray:
        zz = z.copy()
        zz[others] = zo
        return ev.evaluate(to_values(cfg, zz), count=False)[1]

    def workers(fun, points) -> list[np.ndarray]:
        pts = []
        for zo in points:
            zz = z.copy()
            zz[others] = zo
            pts.append(to_values(cfg, zz))
        return [r for _, r in ev.evaluate_many(pts, count=False)]

    sol = _least_squares(
        residuals, z[others], cfg.optimiser, cfg.identifiability.profile_budget, workers
    )
    return min(float(r0 @ r0), float(sol.fun @ sol.fun))
