"""Prediction bands of an ensemble model, the arithmetic: low, central, high per cell.

An ensemble (:class:`npmdm_cli.calibration.registry.Ensemble`) runs each of its member
overlays; per published cell its band is

* ``low`` = the lowest of the members' simulated values, ``high`` = the highest;
* ``central`` = their geometric mean, ``exp(mean(log(value)))``: the cells are compared on
  a log scale (``ratio = simulated / published``), where the geometric mean is the middle.

A cell has no band when a member has no finite value there (a failed run), and no central
value unless every member's value is positive. The band is scored by its **coverage** (the
share of published cells with ``low <= published <= high``; a cell without band counts
as outside) and its **median width** ``high / low``, per :data:`GROUPS` (:func:`coverage`).

A **conformal** band (:func:`conformal_halfwidth`) is ``simulated ×/÷ 10**q`` with ``q``
taken from the out-of-fold errors of cross-validation
(:func:`npmdm_cli.calibration.folds.conformal_band`): its width is set by how far the model
missed on experiments it did not see, not by how much its members disagree. The ``q`` a
model carries is pooled over every scored fold (:data:`POOLED`); its out-of-fold coverage is
that of the leave-one-fold-out bands (:data:`LEAVE_ONE_FOLD_OUT`), each fold's ``q`` from
the other folds, so :func:`band_lines` states both and the ``q`` and coverage per fold.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from npmdm_cli.published.claims import NEW, OLD

CELL = ["experiment", "table", "row", "controller", "metric"]
#: The machine's tables (Chapter 5 and Appendix A.3); the groups below count only these.
MACHINE_TABLES = (4, 5, 6, 7, 8, 9, 14, 15, 16, 17, 18, 19)
#: Groups of published cells scored apart: ``(name, tables or None for all, controllers
#: or None for all)``. High motion: the 1 mm sine of Tables 8/9 and the large motions of
#: Tables 18/19, where the nominal and calibrated models err most.
GROUPS: tuple[tuple[str, tuple[int, ...] | None, tuple[str, ...] | None], ...] = (
    ("overall", None, None),
    ("adaptive", MACHINE_TABLES, NEW),
    ("high-motion adaptive", (8, 9, 18, 19), NEW),
    ("baseline", MACHINE_TABLES, OLD),
)


#: The column groups a conformal band's half-width is calibrated apart (their errors differ).
BAND_GROUPS: dict[str, tuple[str, ...]] = {"adaptive": NEW, "baseline": OLD}

#: The groups a conformal band is scored on, in sample and out of fold alike: as
#: :data:`GROUPS`, but "overall" is the machine tables' banded columns (adaptive and
#: baseline), the cells the band's q was calibrated on, not every published cell (the
#: simulation tables' have no band).
CONFORMAL_GROUPS: tuple[tuple[str, tuple[int, ...] | None, tuple[str, ...] | None], ...] = (
    ("overall", MACHINE_TABLES, (*NEW, *OLD)),
    *GROUPS[1:],
)


#: What a cross-validated model's half-width ``q`` is: the band a new prediction gets.
POOLED = "pooled (the residuals of every scored fold together; not itself scored out of fold)"
#: What its out-of-fold coverage was measured on.
LEAVE_ONE_FOLD_OUT = "the leave-one-fold-out bands (each fold's q from the other folds' cells)"


def times(q: float | None) -> str:
    """``x/÷1.38`` for a half-width ``q`` (log10), ``-`` for none or an infinite one."""
    return f"x/÷{10**q:.2f}" if q is not None and np.isfinite(q) else "-"


def _inside(c: dict) -> str:
    return f"{c['inside']}/{c['n']}" if c.get("n") else "no cell"


def fold_band_lines(per_fold: dict[str, dict[str, dict]]) -> list[str]:
    """One line per scored fold: per column group the ``q`` its cells got (from the other
    folds) and how many of them it covered, ``k/n``
    (:func:`npmdm_cli.calibration.folds.fold_bands`)."""
    return [
        f"{fold}: "
        + ", ".join(f"{g} {times(c['halfwidth_log10'])} {_inside(c)}" for g, c in groups.items())
        for fold, groups in per_fold.items()
    ]


def band_lines(band: dict) -> list[str]:
    """A cross-validated model's conformal band in words
    (:func:`npmdm_cli.calibration.folds.band_record`): the pooled ``q`` it carries, then the
    out-of-fold coverage with what it was measured on, overall and per fold."""
    q = band.get("halfwidth_log10") or {}
    oof = (band.get("out_of_fold_coverage") or {}).get("overall") or {}
    groups = band.get("out_of_fold_coverage") or {}
    folds = sorted(band.get("per_fold") or {})
    over = f" over {', '.join(folds)}" if folds else ""
    lines = [
        f"conformal band at {100 * band['level']:.0f} %, q {POOLED}{over}: "
        + ", ".join(f"{g} {times(v)}" for g, v in q.items())
    ]
    if oof.get("n"):
        width = oof.get("median_width")
        lines.append(
            f"out of fold, measured on {LEAVE_ONE_FOLD_OUT}: {_inside(oof)} = "
            f"{100 * oof['coverage']:.0f} % inside"
            + ("" if width is None else f", median width x{width:.2f}")
            + " ("
            + ", ".join(f"{g} {_inside(groups[g])}" for g in BAND_GROUPS if g in groups)
            + ")"
        )
    else:
        lines.append("out of fold: no cell scored")
    per_fold = band.get("per_fold")
    lines += (
        [f"  {line}" for line in fold_band_lines(per_fold)]
        if per_fold
        else ["  per fold: not in this record"]
    )
    return lines


def band(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(low, central, high)`` per row of ``values`` (cells x members).

    NaN where a member's value is not finite; ``central`` NaN also where one is <= 0.
    """
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v).all(axis=1)
    low = np.full(len(v), np.nan)
    high = np.full(len(v), np.nan)
    central = np.full(len(v), np.nan)
    low[ok] = v[ok].min(axis=1)
    high[ok] = v[ok].max(axis=1)
    pos = ok & (v > 0).all(axis=1)
    central[pos] = np.exp(np.log(v[pos]).mean(axis=1))
    # the mean of logs can round a hair outside [min, max] when the members agree
    central[pos] = np.clip(central[pos], low[pos], high[pos])
    return low, central, high


def conformal_halfwidth(scores: np.ndarray, level: float) -> float:
    """The split-conformal half-width of ``scores`` at coverage ``level``.

    ``scores`` are the calibration cells' |log10(simulated / published)|; the half-width is
    their ``ceil((n + 1) level)``-th smallest (Lei, G'Sell, Rinaldo, Tibshirani, Wasserman,
    JASA 113, 2018, Sec. 2.2), so that a new cell exchangeable with them lies in
    ``simulated ×/÷ 10**halfwidth`` with probability at least ``level``. Infinite when there
    are too few scores for that level (fewer than ``level / (1 - level)``), NaN with none.
    Non-finite scores (failed runs) are dropped.
    """
    a = np.sort(np.asarray(scores, dtype=float))
    a = a[np.isfinite(a)]
    if not a.size:
        return float("nan")
    k = int(np.ceil((a.size + 1) * level))
    return float(a[k - 1]) if k <= a.size else float("inf")


def inside(low, published, high) -> np.ndarray:
    """Whether each published value lies in its band, ends included (NaN: outside)."""
    lo, p, hi = (np.asarray(x, dtype=float) for x in (low, published, high))
    with np.errstate(invalid="ignore"):
        return (lo <= p) & (p <= hi)


def band_frame(wide: pd.DataFrame, members: list[str]) -> pd.DataFrame:
    """``band.csv``: each published cell with the members' simulated values, ``low``,
    ``central``, ``high``, ``width`` (high / low) and ``inside``.

    ``wide`` has a ``simulated_<member>`` column per member (``models/side_by_side.csv``).
    """
    keep = [c for c in [*CELL, "row_value", "published"] if c in wide.columns]
    out = wide[keep].copy()
    sims = wide[[f"simulated_{m}" for m in members]].apply(pd.to_numeric, errors="coerce")
    for m in members:
        out[f"simulated_{m}"] = sims[f"simulated_{m}"].to_numpy()
    low, central, high = band(sims.to_numpy(dtype=float))
    out["low"], out["central"], out["high"] = low, central, high
    with np.errstate(divide="ignore", invalid="ignore"):
        out["width"] = np.where(low > 0, high / low, np.nan)
    out["inside"] = inside(low, pd.to_numeric(out["published"], errors="coerce"), high)
    return out


def conformal_frame(cells: pd.DataFrame, halfwidth: dict[str, float | None]) -> pd.DataFrame:
    """``band.csv`` of one model with a conformal band: each cell's ``simulated ×/÷ 10**q``,
    ``q`` the half-width of its column group (:data:`BAND_GROUPS`; other columns and a
    group without a half-width get no band)."""
    keep = [c for c in [*CELL, "row_value", "published", "simulated"] if c in cells.columns]
    out = cells[keep].copy()
    sim = pd.to_numeric(out["simulated"], errors="coerce").to_numpy(dtype=float)
    q = np.full(len(out), np.nan)
    for group, columns in BAND_GROUPS.items():
        v = halfwidth.get(group)
        q[out["controller"].isin(columns).to_numpy()] = np.nan if v is None else v
    factor = 10.0**q
    out["low"], out["central"], out["high"] = sim / factor, sim, sim * factor
    out["width"] = factor**2
    out["inside"] = inside(
        out["low"], pd.to_numeric(out["published"], errors="coerce"), out["high"]
    )
    return out


def _select(frame: pd.DataFrame, tables, ctrls) -> pd.Series:
    sel = pd.Series(True, index=frame.index)
    if tables is not None:
        sel &= pd.to_numeric(frame["table"], errors="coerce").isin(tables)
    if ctrls is not None:
        sel &= frame["controller"].isin(ctrls)
    return sel


def coverage(bands: pd.DataFrame, groups=GROUPS) -> dict[str, dict]:
    """Per group of ``groups`` (:data:`GROUPS`, or :data:`CONFORMAL_GROUPS`): published
    cells, cells inside, coverage, cells without a band, and the median band width
    high / low (over the cells with a band)."""
    published = pd.to_numeric(bands["published"], errors="coerce")
    out = {}
    for name, tables, ctrls in groups:
        g = bands[_select(bands, tables, ctrls) & np.isfinite(published)]
        n = len(g)
        within = int(inside(g["low"], g["published"], g["high"]).sum())
        width = pd.to_numeric(g["width"], errors="coerce").to_numpy(dtype=float)
        width = width[np.isfinite(width)]
        out[name] = {
            "n": n,
            "inside": within,
            "coverage": within / n if n else None,
            "no_band": int((~np.isfinite(g["low"].to_numpy(dtype=float))).sum()),
            "median_width": float(np.median(width)) if width.size else None,
        }
    return out


def coverage_lines(
    stats: dict[str, dict], band: str = "band (low..high of the members)"
) -> list[str]:
    """The terminal (and report) lines of :func:`coverage`, one per group with cells;
    ``band`` names the band in the header."""
    lines = [f"  {band:<32} {'cells':>5}  coverage  median width"]
    for name, s in stats.items():
        if not s["n"]:
            continue  # a group this (partial) reproduction did not run
        cov = f"{s['inside']}/{s['n']} = {100 * s['coverage']:.0f} %"
        width = "-" if s["median_width"] is None else f"x{s['median_width']:.2f}"
        gap = f" ({s['no_band']} without band)" if s["no_band"] else ""
        lines.append(f"  {name:<32} {s['n']:>5}  {cov:<14} {width}{gap}")
    return lines


def coverage_title(stats: dict[str, dict]) -> str:
    """One line for a figure title: coverage and median width of the cells drawn."""
    s = stats["overall"]
    if not s["n"]:
        return "coverage: no published cell"
    width = "-" if s["median_width"] is None else f"x{s['median_width']:.2f}"
    return (
        f"coverage {s['inside']}/{s['n']} = {100 * s['coverage']:.0f} %, median band width {width}"
    )
