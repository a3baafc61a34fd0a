"""How well a simulation reproduces each published table: fractions of cells and a verdict.

A published table is judged on its cells' ratios ``simulated / published`` (the
``reproduction.csv`` of ``npmdm reproduce``) by how many of them fall within a factor of
the published value, never by a median alone: a median of 1.0 is reached just as well by a
table whose cells scatter a decade either side. The bars were fixed before looking at any
simulated table and are printed beside every verdict (:data:`BARS`):

==================  ================================================================
verdict             bar
==================  ================================================================
reproduced          at least 80 % of the table's cells within x1.5 of the published
partly reproduced   not reproduced, and at least 50 % of the cells within x2
not reproduced      neither
not run             no cell of the table has a finite ratio
==================  ================================================================

"Within xF" means ``1/F <= ratio <= F`` (a symmetric band on a log scale).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

#: The factors whose fractions are reported for every table.
FACTORS: tuple[float, ...] = (1.25, 1.5, 2.0)

REPRODUCED = "reproduced"
PARTLY = "partly reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_RUN = "not run"


@dataclass(frozen=True)
class Bar:
    """A verdict's bar: at least ``fraction`` of the cells within ``x factor``."""

    verdict: str
    factor: float
    fraction: float

    def text(self) -> str:
        """``">= 80 % of cells within x1.5"``."""
        return f">= {self.fraction:.0%} of cells within x{self.factor:g}".replace("%", " %")


#: The bars, strictest first; a table takes the first verdict whose bar it meets.
BARS: tuple[Bar, ...] = (Bar(REPRODUCED, 1.5, 0.8), Bar(PARTLY, 2.0, 0.5))

COLUMNS = [
    "table",
    "metric",
    "cells",
    "median_ratio",
    *[f"within_x{f:g}" for f in FACTORS],
    "verdict",
    "bar",
]


def within(ratio: np.ndarray, factor: float) -> np.ndarray:
    """True where ``1/factor <= ratio <= factor`` (NaN, zero and negative ratios: False)."""
    r = np.asarray(ratio, dtype=float)
    out = np.zeros(r.shape, dtype=bool)
    ok = np.isfinite(r) & (r > 0)
    # a relative margin of 1e-12 keeps a ratio printed as exactly 1.5 inside x1.5
    out[ok] = np.abs(np.log(r[ok])) <= math.log(factor) * (1 + 1e-12)
    return out


def judge(ratio: np.ndarray) -> dict:
    """The statistics and the verdict of one table's cells.

    Returns ``cells`` (finite ratios), ``median_ratio``, ``within_x<F>`` for each of
    :data:`FACTORS` (fractions of the finite cells), ``verdict`` and ``bar`` (the bar the
    verdict met, or for "not reproduced" the bar it missed).
    """
    r = np.asarray(ratio, dtype=float)
    r = r[np.isfinite(r)]
    out: dict = {"cells": int(r.size)}
    if r.size == 0:
        out["median_ratio"] = math.nan
        out.update({f"within_x{f:g}": math.nan for f in FACTORS})
        out.update(verdict=NOT_RUN, bar="no finite cell")
        return out
    out["median_ratio"] = float(np.median(r))
    for f in FACTORS:
        out[f"within_x{f:g}"] = float(within(r, f).mean())
    for bar in BARS:
        if within(r, bar.factor).mean() >= bar.fraction:
            out.update(verdict=bar.verdict, bar=bar.text())
            return out
    out.update(verdict=NOT_REPRODUCED, bar=f"misses {BARS[-1].text()}")
    return out


def table_verdicts(reproduced: pd.DataFrame) -> pd.DataFrame:
    """One row per published table and metric: :data:`COLUMNS`, tables in numeric order."""
    import pandas as pd

    rows = []
    if reproduced.empty:
        return pd.DataFrame(columns=COLUMNS)
    for (table, metric), g in reproduced.groupby(["table", "metric"], sort=True):
        rows.append({"table": int(table), "metric": metric, **judge(g["ratio"].to_numpy())})
    return pd.DataFrame(rows, columns=COLUMNS)


def percent(x: float) -> str:
    """A fraction as ``"20 %"`` (``"-"`` for NaN)."""
    return "-" if not np.isfinite(x) else f"{100 * x:.0f} %"


def summary_line(row) -> str:
    """``Table  4 max_error_nm  66 cells  median x0.81  within x1.25/x1.5/x2: 12/20/35 %  ...``.

    The median is never printed without the fractions beside it.
    """
    fr = "/".join(
        "-" if not np.isfinite(row[f"within_x{f:g}"]) else f"{100 * row[f'within_x{f:g}']:.0f}"
        for f in FACTORS
    )
    med = "-" if not np.isfinite(row["median_ratio"]) else f"x{row['median_ratio']:.3g}"
    bands = "/".join(f"x{f:g}" for f in FACTORS)
    return (
        f"  Table {int(row['table']):>2} {row['metric']:<13} {int(row['cells']):>3} cells  "
        f"median {med:<7} within {bands}: {fr:>11} %  {row['verdict']} ({row['bar']})"
    )


def verdict_cell(row) -> str:
    """A table's verdict in a few words with the shares of cells its bars count, e.g.
    ``"partly (67 % within ×1.5, 95 % within ×2, median ×1.03)"`` (the README's "What
    reproduces" table).

    A reproduced table shows its share within x1.5 (the bar it met), a not reproduced one its
    share within x2 (the bar it missed), a partly reproduced one both, in that order: within
    x1.5 (the bar it missed), then within x2 (the bar it met).
    """
    if row["verdict"] == NOT_RUN:
        return NOT_RUN
    factors = {REPRODUCED: [BARS[0]], PARTLY: list(BARS)}.get(row["verdict"], [BARS[-1]])
    shares = ", ".join(
        f"{100 * row[f'within_x{b.factor:g}']:.0f} % within ×{b.factor:g}" for b in factors
    )
    word = {REPRODUCED: "**reproduced**", PARTLY: "partly"}.get(row["verdict"], row["verdict"])
    return f"{word} ({shares}, median ×{row['median_ratio']:.3g})"


def summary_lines(reproduced: pd.DataFrame) -> list[str]:
    """:func:`summary_line` for every table and metric of a reproduction."""
    return [summary_line(r) for _, r in table_verdicts(reproduced).iterrows()]


def table_level(verdicts: pd.DataFrame) -> dict[int, str]:
    """Table -> one verdict over its metrics: the weakest of them (Tables 2, 3, 13 have two)."""
    order = [REPRODUCED, PARTLY, NOT_REPRODUCED, NOT_RUN]
    out: dict[int, str] = {}
    for table, g in verdicts.groupby("table", sort=True):
        ran = [v for v in g["verdict"] if v != NOT_RUN]
        out[int(table)] = max(ran, key=order.index) if ran else NOT_RUN
    return out


def overview(nominal: dict[int, str], model: dict[int, str] | None = None) -> dict[str, list[int]]:
    """Which tables reproduce under the nominal simulation, under the model, under neither.

    ``nominal`` and ``model`` map a table to its verdict (:func:`table_level`). Returns the
    lists ``nominal``, ``model`` (tables "reproduced" there), ``partly`` (partly reproduced
    under one of them and reproduced under none) and ``neither``; a table not run under
    any is left out.
    """
    model = model or {}
    tables = sorted(set(nominal) | set(model))
    out: dict[str, list[int]] = {"nominal": [], "model": [], "partly": [], "neither": []}
    for t in tables:
        vs = [nominal.get(t, NOT_RUN), model.get(t, NOT_RUN)]
        if all(v == NOT_RUN for v in vs):
            continue
        if vs[0] == REPRODUCED:
            out["nominal"].append(t)
        if vs[1] == REPRODUCED:
            out["model"].append(t)
        if REPRODUCED not in vs:
            out["partly" if PARTLY in vs else "neither"].append(t)
    return out


def bars_text() -> str:
    """The verdicts' bars in one sentence, for captions and the terminal."""
    parts = [f"{b.verdict}: {b.text()}" for b in BARS]
    return "; ".join(parts) + f"; otherwise {NOT_REPRODUCED}"
