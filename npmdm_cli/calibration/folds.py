"""Cross-validation by experiment: the folds, their protocols and the predictive scores.

A machine model is judged by how well it predicts experiments it was not fitted on. The
folds are the thesis's experiment groups (:data:`~npmdm_cli.calibration.protocol.FOLDS`): the amplitude sweep at 0.2 Hz
(Tables 4/5), the frequency sweeps at 100 nm (6/7) and 1 mm (8/9), the amplitudes at 0.1 Hz
(14/15), the steps (16/17) and the velocities (18/19). For each fold every free parameter
is fitted on the other folds' cells (baseline and adaptive columns alike, as the
calibration's protocol allows) and the fold is predicted (:func:`fold_protocol`: the
fold's tables become its hold-out).

The predictive score is computed over the held-out cells of the folds a structure was
*not* formed on (:func:`cv_scores`): a calibration config names the folds its structure
looked at (``cross_validation.looked_at``), and those folds are left out of its scores,
whatever their fit.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration.protocol import HIGH_MOTION, NEW_COLUMNS, OLD_COLUMNS, Protocol
from npmdm_cli.published.bands import (
    BAND_GROUPS,
    CONFORMAL_GROUPS,
    LEAVE_ONE_FOLD_OUT,
    POOLED,
    band,
    conformal_halfwidth,
    coverage,
    fold_band_lines,
    inside,
    times,
)


def fold_of(tables: Iterable, folds: dict[str, tuple]) -> set[str]:
    """The folds the ``tables`` fall in."""
    tables = set(tables)
    return {name for name, ts in folds.items() if tables & set(ts)}


def fold_problem(folds: dict[str, tuple], cfg: Any) -> str | None:
    """Why the calibration ``cfg`` cannot be cross-validated over ``folds`` (None if it can).

    Each experiment's tables must lie in one fold; every fold must leave an experiment to
    fit; a parameter set ``only`` in experiments of one fold has nothing to fit it, and no
    value to predict with, when that fold is held out.
    """
    where = {}
    for i, e in enumerate(cfg.experiments):
        hit = sorted(fold_of(e.tables, folds))
        if len(hit) > 1:
            return f"experiments.{i}: tables {e.tables} span the folds {hit}"
        where[e.config] = hit[0] if hit else None
    for fold in folds:
        if all(f == fold for f in where.values()):
            return (
                f"cross_validation.folds.{fold}: every experiment is in it: "
                "nothing is left to fit when it is held out"
            )
        for key, p in cfg.parameters.items():
            if p.only and all(where.get(c) == fold for c in p.only):
                return (
                    f"parameters.{key}: only {p.only} lie in fold {fold}: nothing fits it "
                    "when that fold is held out, and it has no value to predict with"
                )
    return None


def fold_protocol(base: Protocol, fold: str, folds: dict[str, tuple], configs: Iterable[str]):
    """``base`` with ``fold``'s tables taken out of training and made the hold-out.

    Every column of the fold's tables is hold-out (``holdout_controllers_in_train_tables``
    is empty: no column of a held-out table may train); ``configs`` are the experiment
    configs that simulate the fold (their hold-out cells are predicted).
    """
    held = tuple(folds[fold])
    return replace(
        base,
        name=f"{base.name}-without-{fold}",
        train_tables=tuple(t for t in base.train_tables if t not in held),
        holdout_tables=held,
        holdout_controllers_in_train_tables=(),
        holdout_experiments=tuple(configs),
    )


def _median(cells: pd.DataFrame) -> dict[str, Any]:
    r = cells["ratio"].to_numpy(dtype=float)
    good = np.isfinite(r) & (r > 0)
    a = np.abs(np.log10(r[good]))
    out: dict[str, Any] = {"n": int(len(r)), "n_missing": int((~good).sum())}
    if len(a):
        med = float(np.median(a))
        out.update(
            median_abs_log10=med,
            median_factor=float(10**med),
            within_x1_5=float(np.mean(a <= np.log10(1.5) + 1e-12)),
        )
    return out


def cv_scores(predicted: pd.DataFrame, looked_at: Iterable[str] = ()) -> dict[str, Any]:
    """The cross-validated scores of the out-of-fold predictions.

    Parameters
    ----------
    predicted : DataFrame
        Every fold's held-out cells as predicted by its own fit: columns ``fold``,
        ``table``, ``controller`` and ``ratio`` (simulated / published).
    looked_at : iterable of str
        Folds the model's structure was formed by looking at: left out of every score.

    Returns
    -------
    dict
        ``adaptive`` (the thesis's controllers: new MRAC, MRAC-UN, DFMRAC, DFMRAC-UN),
        ``high_motion_adaptive`` (those in Tables 8/9 and 18/19), ``baseline`` (PI-SFC and
        the old MRAC) and ``all``: each the count, the median |log10 ratio| (a cell
        without a value is counted in ``n_missing``, not in the median) and the share
        within x1.5; ``per_fold`` the same per fold; ``scored_folds`` and ``looked_at``.
    """
    looked = sorted(set(looked_at))
    scored = predicted[~predicted["fold"].isin(looked)]
    adaptive = scored[scored["controller"].isin(NEW_COLUMNS)]
    return {
        "scored_folds": sorted(set(scored["fold"])),
        "looked_at": looked,
        "adaptive": _median(adaptive),
        "high_motion_adaptive": _median(adaptive[adaptive["table"].isin(HIGH_MOTION)]),
        "baseline": _median(scored[scored["controller"].isin(OLD_COLUMNS)]),
        "all": _median(scored),
        "per_fold": {
            f: {
                "adaptive": _median(g[g["controller"].isin(NEW_COLUMNS)]),
                "baseline": _median(g[g["controller"].isin(OLD_COLUMNS)]),
            }
            for f, g in predicted.groupby("fold", sort=False)
        },
    }


#: Coverage level of the band a cross-validated model carries (``--model``'s band).
BAND_LEVEL = 0.8


def band_record(predicted: pd.DataFrame, scored: Iterable[str], level: float = BAND_LEVEL):
    """The conformal band a cross-validated model carries into its overlay: ``level``,
    per column group the half-width pooled over every scored fold (None: no finite band;
    the band a new prediction gets, itself scored on no fold), the coverage of the
    leave-one-fold-out bands on the scored folds (:func:`conformal_band`) and, per scored
    fold, the half-width its cells got and their coverage (:func:`fold_bands`)."""
    cells, q = conformal_band(predicted, scored, level)
    return {
        "kind": "conformal",
        "level": level,
        "halfwidth_log10": {g: (v if np.isfinite(v) else None) for g, v in q.items()},
        "out_of_fold_coverage": coverage(cells, CONFORMAL_GROUPS),
        "per_fold": fold_bands(cells),
        "scored_folds": sorted(set(scored)),
    }


def fold_bands(cells: pd.DataFrame) -> dict[str, dict[str, dict]]:
    """Per scored fold and column group (:data:`~npmdm_cli.published.bands.BAND_GROUPS`) of
    :func:`conformal_band`'s cells: the half-width its cells got (from the other folds'
    cells; None if not finite), the published cells ``n`` and those ``inside`` the band."""
    published = pd.to_numeric(cells["published"], errors="coerce")
    out: dict[str, dict[str, dict]] = {}
    for fold, g in cells[np.isfinite(published)].groupby("fold", sort=True):
        out[str(fold)] = {}
        for group, columns in BAND_GROUPS.items():
            c = g[g["controller"].isin(columns)]
            q = pd.to_numeric(c["halfwidth_log10"], errors="coerce").to_numpy(dtype=float)
            q = q[np.isfinite(q)]
            out[str(fold)][group] = {
                "halfwidth_log10": float(q.max()) if q.size else None,
                "n": int(len(c)),
                "inside": int(inside(c["low"], c["published"], c["high"]).sum()),
            }
    return out


def conformal_band(
    predicted: pd.DataFrame, scored: Iterable[str], level: float
) -> tuple[pd.DataFrame, dict[str, float]]:
    """Cross-conformal bands of one structure's out-of-fold predictions.

    Each scored fold's cells get ``simulated ×/÷ 10**q``, ``q`` the conformal half-width
    (:func:`~npmdm_cli.published.bands.conformal_halfwidth`) of the |log10 ratio| of the
    *other* scored folds' cells in the same column group (:data:`~npmdm_cli.published.bands.BAND_GROUPS`): no cell's
    band is calibrated on its own fold, so the coverage measured on it is a prediction's.
    Folds the structure looked at are not in ``scored`` and calibrate nothing.

    Returns
    -------
    (DataFrame, dict)
        The cells with ``low``, ``central`` (= simulated), ``high``, ``width`` and
        ``halfwidth_log10``; and per group the half-width from every scored fold, the band a
        new prediction of the structure gets.
    """
    scored = sorted(set(scored))
    p = predicted[predicted["fold"].isin(scored)].reset_index(drop=True)
    sim = pd.to_numeric(p["simulated"], errors="coerce").to_numpy(dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.abs(np.log10(pd.to_numeric(p["ratio"], errors="coerce").to_numpy(dtype=float)))
    q = np.full(len(p), np.nan)
    overall = {}
    for group, columns in BAND_GROUPS.items():
        in_group = p["controller"].isin(columns).to_numpy()
        overall[group] = conformal_halfwidth(r[in_group], level)
        for fold in scored:
            here = in_group & (p["fold"] == fold).to_numpy()
            q[here] = conformal_halfwidth(r[in_group & ~(p["fold"] == fold).to_numpy()], level)
    with np.errstate(invalid="ignore", over="ignore"):
        factor = 10.0**q
    out = p.assign(
        low=sim / factor, central=sim, high=sim * factor, width=factor**2, halfwidth_log10=q
    )
    return out, overall


def _predicted(doc: dict[str, Any]) -> pd.DataFrame:
    """The finished folds' predicted cells of one calibration.json document."""
    frames = [
        pd.DataFrame(f["cells"]).assign(fold=name)
        for name, f in (doc.get("folds") or {}).items()
        if f.get("status") == "finished" and f.get("cells")
    ]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def compare(
    docs: dict[str, dict[str, Any]], tolerance: float = 0.05, level: float = 0.8
) -> dict[str, Any]:
    """Cross-validated structures side by side, and the band of those near the best.

    Parameters
    ----------
    docs : dict
        Structure name -> its cross-validation's ``calibration.json``.
    tolerance : float
        A structure joins the ensemble when its adaptive median |log10| over the common
        folds is within this of the best one's (0.05: a factor 1.12).
    level : float
        Coverage level of each structure's conformal band (:func:`conformal_band`).

    Returns
    -------
    dict
        ``common_folds`` (the finished folds no structure looked at), per structure its
        ``scores`` on its own scored folds and ``common`` on the common folds, the
        ``members`` within ``tolerance``, and ``band`` (:func:`npmdm_cli.published.bands.coverage`
        of the members' out-of-fold predictions, per cell ``low..high`` over the members:
        every value in it comes from a fit that did not see the cell's fold); per
        structure also ``conformal``: its cross-conformal band's half-widths and coverage on
        its scored folds.
    """
    preds = {name: _predicted(doc) for name, doc in docs.items()}
    looked = set().union(
        *(d.get("cross_validation", {}).get("looked_at", []) for d in docs.values())
    )
    finished = [set(p["fold"]) if len(p) else set() for p in preds.values()]
    common = sorted(set.intersection(*finished) - looked) if finished else []
    out: dict[str, Any] = {"common_folds": common, "tolerance": tolerance, "structures": {}}
    for name, p in preds.items():
        doc = docs[name]
        first = next(iter(doc.get("folds") or {}), None)
        out["structures"][name] = {
            "parameters": sorted(doc["folds"][first].get("parameters", {})) if first else [],
            "scores": cv_scores(p, doc.get("cross_validation", {}).get("looked_at", [])),
            "common": cv_scores(p[p["fold"].isin(common)]) if len(p) else {},
        }
        if len(p):
            scored = out["structures"][name]["scores"]["scored_folds"]
            cells, halfwidth = conformal_band(p, scored, level)
            out["structures"][name]["conformal"] = {
                "level": level,
                "halfwidth_log10": halfwidth,
                "coverage": coverage(cells),
                "per_fold": fold_bands(cells),
            }
    med = {
        n: s["common"].get("adaptive", {}).get("median_abs_log10", np.inf)
        for n, s in out["structures"].items()
    }
    best = min(med.values()) if med else np.inf
    members = [n for n, m in med.items() if np.isfinite(m) and m <= best + tolerance]
    out["members"] = members
    if members:
        key = ["table", "row", "controller", "metric"]
        wide = None
        for n in members:
            p = preds[n][preds[n]["fold"].isin(common)]
            p = p.assign(table=p["table"].astype(str))[[*key, "published", "simulated"]]
            p = p.rename(columns={"simulated": f"simulated_{n}"})
            wide = p if wide is None else wide.merge(p.drop(columns="published"), on=key)
        low, central, high = band(wide[[f"simulated_{n}" for n in members]].to_numpy(dtype=float))
        wide = wide.assign(low=low, central=central, high=high)
        with np.errstate(divide="ignore", invalid="ignore"):
            wide["width"] = np.where(low > 0, high / low, np.nan)
        out["band"] = coverage(wide)
        out["band_cells"] = wide
    return out


def conformal_lines(res: dict[str, Any], level: float) -> list[str]:
    """The terminal lines of each structure's conformal band (:func:`compare`): the pooled
    half-widths it carries, the coverage and width of its leave-one-fold-out bands, and
    per scored fold the half-width its cells got and their coverage ``k/n``."""

    def pct(c: dict) -> str:
        return f"{c['inside']}/{c['n']} = {100 * c['coverage']:.0f} %" if c["n"] else "-"

    def x(q: float) -> str:
        return times(q).replace("x/÷", "x")

    lines = [
        f"conformal band at {100 * level:.0f} % (simulated x/÷ 10^q per column group; scored "
        f"folds only): q {POOLED}; coverage and width of {LEAVE_ONE_FOLD_OUT}, the band that "
        "was scored out of fold, and per fold its q and coverage:",
        f"  {'structure':<20} {'q pooled':>10} {'q pooled':>10}  {'coverage':<15} "
        f"{'adaptive':<15} {'high-motion':<13} {'baseline':<13} {'width':>7}",
        f"  {'':<20} {'adaptive':>10} {'baseline':>10}",
    ]
    for name, s in res["structures"].items():
        c = s.get("conformal")
        if not c:
            continue
        q, cov = c["halfwidth_log10"], c["coverage"]
        width = cov["overall"]["median_width"]
        lines.append(
            f"  {name:<20} {x(q['adaptive']):>10} {x(q['baseline']):>10}  "
            f"{pct(cov['overall']):<15} {pct(cov['adaptive']):<15} "
            f"{pct(cov['high-motion adaptive']):<13} {pct(cov['baseline']):<13} "
            f"{'-' if width is None else f'x{width:.2f}':>7}"
        )
        lines += [f"    {line}" for line in fold_band_lines(c.get("per_fold") or {})]
    return lines
