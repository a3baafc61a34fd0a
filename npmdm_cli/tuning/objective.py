"""The tuning objective: a parameter vector -> the tuned controller on every scenario and
model -> errors -> one number, robust over the models, with the constraints as penalties.

Each run contributes the decimal logs of its RMSE (Eq. 35) and maximum error (Eq. 36) in
nm; a failed run counts as ``failed_penalty_log10`` for both. For one model ``m``,

.. math:: J_m = \\frac{\\sum_s w_s \\overline{(a \\log_{10} e^{rms}_{s,r} + b \\log_{10}
   e^{max}_{s,r})}^{\\,r}}{(a + b) \\sum_s w_s},

the mean over the rows ``r`` of scenario ``s`` (weight ``w_s``; ``a, b``: ``rmse_weight``
and ``max_error_weight``), plus the penalty of the model's saturation constraint. The
models (or ensemble members) are aggregated by :func:`aggregate` (mean, worst or a
quantile), and the design's constraints (positive-definite ``P`` of Eq. 44, margins of the
nominal loop, weight growth on a drift scenario) add their penalties:
``constraint_penalty_log10 * (1 + relative excess)`` each.

``least_squares`` gets :func:`residual_vector`, whose squared norm is ``J + FLOOR_LOG10``
exactly (each term ``sqrt(weight (log10 e + FLOOR_LOG10))``), so both optimisers minimise
the same ``J``. The noise seeds of every row are pinned to the baseline's (common random
numbers), so that ``J`` is a deterministic function of the parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from npmdm_cli.tuning.config import ObjectiveConfig

#: An error of ``10**-FLOOR_LOG10`` nm contributes nothing: far below any noise floor.
FLOOR_LOG10 = 3.0


def log_errors(
    rmse_nm: np.ndarray, max_nm: np.ndarray, ok: np.ndarray, obj: ObjectiveConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Per run ``(log10 RMSE, log10 max error)`` in nm; failed or non-positive: the penalty."""
    pen = obj.failed_penalty_log10
    out = []
    for e in (rmse_nm, max_nm):
        e = np.asarray(e, dtype=float)
        good = np.asarray(ok, dtype=bool) & np.isfinite(e) & (e > 0)
        out.append(np.where(good, np.log10(np.where(good, e, 1.0)), pen))
    return out[0], out[1]


@dataclass
class Term:
    """One scenario of one model: its rows' log errors and its weight."""

    log_rmse: np.ndarray
    log_max: np.ndarray
    weight: float


def model_score(terms: list[Term], obj: ObjectiveConfig) -> float:
    """``J_m`` without penalties: the weighted mean over scenarios of the rows' mean."""
    a, b = obj.rmse_weight, obj.max_error_weight
    num = sum(t.weight * float(np.mean(a * t.log_rmse + b * t.log_max)) for t in terms)
    return num / ((a + b) * sum(t.weight for t in terms))


def model_residuals(terms: list[Term], obj: ObjectiveConfig) -> np.ndarray:
    """Terms ``sqrt(c_i (log10 e_i + FLOOR_LOG10))`` with ``sum c_i = 1``: squared norm
    ``model_score + FLOOR_LOG10`` (errors below the floor clipped to it)."""
    a, b = obj.rmse_weight, obj.max_error_weight
    total = (a + b) * sum(t.weight for t in terms)
    parts = []
    for t in terms:
        n = len(t.log_rmse)
        for w, logs in ((a, t.log_rmse), (b, t.log_max)):
            c = t.weight * w / (n * total)
            parts.append(np.sqrt(c * np.maximum(logs + FLOOR_LOG10, 0.0)))
    return np.concatenate(parts)


def pick(scores: np.ndarray, how: str, q: float = 0.9) -> np.ndarray:
    """Weights over the models that :func:`aggregate` applies: ``1/M`` each for mean; for
    worst and quantile, 1 at the model whose score it is (nearest rank, the higher)."""
    scores = np.asarray(scores, dtype=float)
    m = scores.size
    w = np.zeros(m)
    if how == "mean":
        return np.full(m, 1.0 / m)
    if how == "worst":
        w[int(np.argmax(scores))] = 1.0
        return w
    if how == "quantile":
        order = np.argsort(scores, kind="stable")
        rank = min(m - 1, max(0, math.ceil(q * m) - 1))
        w[order[rank]] = 1.0
        return w
    raise ValueError(f"aggregate {how!r}: expected mean, worst or quantile")


def aggregate(scores: np.ndarray, how: str, q: float = 0.9) -> float:
    """The models' scores in one: their mean, the worst, or the ``q``-quantile (nearest
    rank: the smallest score at least a fraction ``q`` of the models reach or exceed)."""
    scores = np.asarray(scores, dtype=float)
    return float(pick(scores, how, q) @ scores)


def penalty(value: float, limit: float, obj: ObjectiveConfig, upper: bool = True) -> float:
    """``constraint_penalty_log10 * (1 + relative excess)`` if ``value`` is beyond
    ``limit`` (above it with ``upper``, else below), else 0. The excess is capped at 10."""
    if not np.isfinite(value):
        return obj.constraint_penalty_log10 * 11.0
    excess = value - limit if upper else limit - value
    if excess <= 0:
        return 0.0
    rel = min(10.0, excess / abs(limit)) if limit else 10.0
    return obj.constraint_penalty_log10 * (1.0 + rel)


def combine(
    per_model: dict[str, tuple[list[Term], float]],
    global_penalties: dict[str, float],
    obj: ObjectiveConfig,
) -> tuple[float, np.ndarray, dict[str, float]]:
    """``(J, residual vector, per-model J_m)`` from each model's terms and penalty and the
    design's penalties; ``|residuals|^2 = J + FLOOR_LOG10``."""
    names = list(per_model)
    scores = np.array(
        [model_score(per_model[m][0], obj) + per_model[m][1] for m in names], dtype=float
    )
    w = pick(scores, obj.aggregate, obj.q)
    parts = []
    for wi, m in zip(w, names, strict=True):
        if wi > 0:
            terms, pen = per_model[m]
            parts.append(np.sqrt(wi) * model_residuals(terms, obj))
            parts.append(np.sqrt([wi * pen]))
    extra = np.array([global_penalties[k] for k in sorted(global_penalties)], dtype=float)
    parts.append(np.sqrt(extra))
    j = float(w @ scores) + float(extra.sum())
    return j, np.concatenate(parts), dict(zip(names, map(float, scores), strict=True))


__all__ = ["FLOOR_LOG10", "Term", "aggregate", "combine", "log_errors", "model_residuals",
           "model_score", "penalty", "pick"]  # fmt: skip
