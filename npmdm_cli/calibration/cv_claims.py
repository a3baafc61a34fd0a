"""The thesis's claims judged out of fold: each cell predicted by a fit that never saw it.

A cross-validation's ``calibration.json`` keeps, per fold, every published cell of the
fold as predicted by the fit on the other folds (:mod:`npmdm_cli.calibration.crossval`).
:func:`out_of_fold_claims` computes each claim of :data:`~npmdm_cli.published.claims.CLAIMS`
that reads published table cells (:attr:`~npmdm_cli.published.claims.Claim.tables`) from
those predictions, with the claim's own formula and criterion (two-sided, as in-sample: a
reduction or a bound claim's spread holds within
:data:`~npmdm_cli.published.claims.TOLERANCE_POINTS` points of the published one,
:func:`~npmdm_cli.published.claims.bound_verdict`;
:class:`~npmdm_cli.published.cell_source.SimulatedCells`).

A claim is scorable for a structure only if every fold its cells lie in has a finished
fit and none of them is a fold the structure was formed by looking at
(``cross_validation.looked_at``); otherwise it is "not scorable", with the reason. The
claims that read no table cell (weight traces, reduced presets, the SNR-DOB of Fig. 60)
are "not cell-based".
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration.folds import fold_of
from npmdm_cli.calibration.protocol import FOLDS
from npmdm_cli.published.cell_source import SimulatedCells
from npmdm_cli.published.claims import CLAIMS, TOLERANCE_POINTS

HOLDS, FAILS = "holds", "does not hold"
NOT_SCORABLE, NOT_CELLS = "not scorable", "not cell-based"

BAR = (
    f"two-sided as in-sample: a claim holds when its predicted statistic (a reduction, or a "
    f"bound claim's spread or improvement) is within +-{TOLERANCE_POINTS:.0f} points of the "
    "published one"
)

COLUMNS = ["claim", "source", "tables", "folds", "verdict", "published", "simulated",
           "criterion", "holds", "note"]  # fmt: skip


class NoOutOfFold(ValueError):
    """A record with no finished fold that kept its predicted cells."""


def _tables(name: str, fold: dict[str, Any], cells: pd.DataFrame | None = None) -> tuple:
    """A fold's held-out tables: its record's ``tables`` (``calibrate`` always writes them),
    else the standard fold of that name, else (a hand-written record) its cells' tables."""
    if fold.get("tables"):
        return tuple(fold["tables"])
    if name in FOLDS:
        return FOLDS[name]
    if cells is None:
        cells = pd.DataFrame(fold.get("cells") or {"table": []})
    return tuple(cells["table"].unique())


def out_of_fold_cells(folds: dict[str, Any]) -> pd.DataFrame:
    """Every finished fold's predicted cells of its own tables, with a ``fold`` column.

    Only cells of the fold's tables are kept: those are the ones its fit never saw.

    Raises
    ------
    NoOutOfFold
        No fold finished with predicted cells.
    """
    frames = []
    for name, f in (folds or {}).items():
        if f.get("status") != "finished" or not f.get("cells"):
            continue
        c = pd.DataFrame(f["cells"])
        own = c["table"].astype(str).isin([str(t) for t in _tables(name, f, c)])
        frames.append(c[own].assign(fold=name))
    if not frames:
        raise NoOutOfFold("no finished fold with out-of-fold predictions (folds.*.cells)")
    return pd.concat(frames, ignore_index=True)


def out_of_fold_claims(folds: dict[str, Any], looked_at: Iterable[str] = ()) -> pd.DataFrame:
    """Every claim's out-of-fold verdict (:data:`COLUMNS`) from a record's ``folds``.

    Parameters
    ----------
    folds : dict
        ``calibration.json``'s ``folds``: per fold its ``tables``, ``status`` and ``cells``
        (the fold's published cells as predicted by the fit on the other folds). A fold of
        :data:`~npmdm_cli.calibration.protocol.FOLDS` the record did not run keeps its
        tables (unless the record's folds hold one of them), so that a claim in it is
        named for the right reason.
    looked_at : iterable of str
        The folds the structure was formed on: a claim with a cell there is not scorable.
    """
    cells = out_of_fold_cells(folds)
    looked = set(looked_at)
    where = {name: _tables(name, f) for name, f in folds.items()}
    recorded = {t for ts in where.values() for t in ts}
    # a fold that did not run keeps its place if the record's folds are the standard ones
    where |= {k: ts for k, ts in FOLDS.items() if k not in where and not set(ts) & recorded}
    finished = {name for name, f in folds.items() if f.get("status") == "finished"}
    rows = []
    for c in CLAIMS:
        row = {"claim": c.text, "source": c.source, "tables": " ".join(map(str, c.tables))}
        row.update(published="", simulated="", criterion="", holds=None)
        need = fold_of(c.tables, where)
        row["folds"] = " ".join(sorted(need))
        placed = {t for t in c.tables if fold_of([t], where)}
        if not c.tables:
            row.update(verdict=NOT_CELLS, note=c.not_cells)
            rows.append(row)
            continue
        missing = sorted(set(c.tables) - placed)
        undone = sorted(need - finished)
        out, why = None, ""
        if missing or undone:
            why = "; ".join(
                ([f"Tables {missing} in no fold of the record"] if missing else [])
                + ([f"fold(s) not run or not finished: {', '.join(undone)}"] if undone else [])
            )
        else:
            try:
                out = c.compute(SimulatedCells(cells[cells["fold"].isin(need)]))
            except (KeyError, ValueError) as exc:
                why = f"not evaluated: {exc}"
        if out is not None:
            row.update({k: out[k] for k in ("published", "simulated", "criterion")})
        if need & looked:  # shown as the docs show a looked-at fold's score, not scored
            why = f"cells in fold(s) the structure looked at: {', '.join(sorted(need & looked))}"
            if out is not None:
                why += f" (shown, not scored: it would {'' if out['holds'] else 'not '}hold)"
            row.update(verdict=NOT_SCORABLE, note=why)
        elif out is None:
            row.update(verdict=NOT_SCORABLE, note=why)
        else:
            row.update(
                holds=bool(out["holds"]),
                verdict=HOLDS if out["holds"] else FAILS,
                note=out.get("note", ""),
            )
        rows.append(row)
    return pd.DataFrame(rows, columns=COLUMNS)


def claims_record(folds: dict[str, Any], looked_at: Iterable[str] = ()) -> dict[str, Any]:
    """The out-of-fold claims as ``calibration.json`` keeps them (``cross_validation.claims``):
    the counts, the bar and one entry per claim."""
    t = out_of_fold_claims(folds, looked_at)
    v = t["verdict"]
    return {
        "bar": BAR,
        "n": int(len(t)),
        "holds": int((v == HOLDS).sum()),
        "scorable": int(v.isin([HOLDS, FAILS]).sum()),
        "not_scorable": int((v == NOT_SCORABLE).sum()),
        "not_cell_based": int((v == NOT_CELLS).sum()),
        "claims": [
            {k: (None if isinstance(x, float) and np.isnan(x) else x) for k, x in r.items()}
            for r in t.to_dict(orient="records")
        ],
    }


def claims_lines(rec: dict[str, Any], *, detail: bool = True) -> list[str]:
    """The terminal lines of :func:`claims_record`: the count, then one line per claim."""
    lines = [
        f"claims out of fold: {rec['holds']} of {rec['scorable']} scorable hold "
        f"({rec['not_scorable']} not scorable, {rec['not_cell_based']} not cell-based; "
        f"{rec['bar']})"
    ]
    if detail:
        for c in rec["claims"]:
            sim = "" if c["simulated"] in ("", None) else f" (simulated {c['simulated']}, "
            sim += "" if not sim else f"published {c['published']})"
            why = f": {c['note']}" if c["note"] else ""
            lines.append(f"  {c['verdict']:<14} {c['claim']}{sim}{why}")
    return lines


def compare_lines(records: dict[str, dict[str, Any]]) -> list[str]:
    """Structures side by side: per structure the out-of-fold count, then one line per
    claim with each structure's verdict (``holds``, ``fails``, ``-`` not scorable,
    ``n/c`` not cell-based)."""
    short = {HOLDS: "holds", FAILS: "fails", NOT_SCORABLE: "-", NOT_CELLS: "n/c"}
    names = list(records)
    lines = [f"claims out of fold ({BAR}):"]
    for name, rec in records.items():
        lines.append(
            f"  {name:<22} {rec['holds']} of {rec['scorable']} scorable hold, "
            f"{rec['not_scorable']} not scorable, {rec['not_cell_based']} not cell-based"
        )
    common = os.path.commonprefix(names) if len(names) > 1 else ""
    common = common[: common.rfind("_") + 1]  # machine_cv, machine_cv_h3 -> cv, cv_h3
    label = [n[len(common) :] or n for n in names]
    width = max([len(n) for n in label] + [5])
    lines.append("  " + " ".join(f"{n:>{width}}" for n in label) + "  claim")
    for i, c in enumerate(CLAIMS):
        marks = " ".join(f"{short[records[n]['claims'][i]['verdict']]:>{width}}" for n in names)
        lines.append(f"  {marks}  {c.text[:70]}")
    return lines


def claims_table(records: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """Structures' :func:`claims_record` in long form: ``structure`` then :data:`COLUMNS`."""
    rows = [{"structure": n, **c} for n, rec in records.items() for c in rec["claims"]]
    return pd.DataFrame(rows, columns=["structure", *COLUMNS])


__all__ = [
    "BAR",
    "COLUMNS",
    "NoOutOfFold",
    "claims_lines",
    "claims_record",
    "claims_table",
    "compare_lines",
    "out_of_fold_cells",
    "out_of_fold_claims",
]
