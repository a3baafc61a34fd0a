"""Simulated values of published cells, given cell by cell (:class:`SimulatedCells`).

The claims (:mod:`npmdm_cli.published.claims`) read a table's simulated metric either from a
results folder's ``runs.csv`` or from a :class:`SimulatedCells`, e.g. a cross-validation's
out-of-fold predictions, in the same shape, so that one formula serves both.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.published.tables import load_published

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas


@functools.cache
def published() -> pd.DataFrame:
    """The published cells, read once per process (only filtered, never modified)."""
    return load_published()


class SimulatedCells:
    """Simulated values of published cells, given cell by cell instead of as runs.

    Parameters
    ----------
    cells : DataFrame
        Columns ``table``, ``row`` (the published row label), ``controller``, ``metric``
        and ``simulated``; one row per cell.

    :meth:`table` returns a published table's simulated values in the shape the claims
    read from ``runs.csv`` (rows the row key's value, columns the controllers), and refuses
    a table that misses one of its published cells or has a cell without a finite value.
    """

    def __init__(self, cells: pd.DataFrame):
        self.cells = cells.assign(table=cells["table"].astype(str), row=cells["row"].astype(str))

    def table(self, table: int, metric: str) -> pd.DataFrame:
        import pandas as pd  # late: what is reused from a stamp needs no pandas

        pub = published()
        pub = pub[(pub["table"] == table) & (pub["metric"] == metric) & (pub["row_key"] != "")]
        c = self.cells[(self.cells["table"] == str(table)) & (self.cells["metric"] == metric)]
        value = dict(zip(pub["row_label"].astype(str), pub["row_value"], strict=False))
        c = c.assign(
            row_value=c["row"].map(value),
            simulated=pd.to_numeric(c["simulated"], errors="coerce"),
        )
        want = pub.pivot_table(
            index="row_value", columns="controller", values="value", aggfunc="first"
        )
        sim = want * np.nan
        for (v, ctrl), x in c.groupby(["row_value", "controller"])["simulated"].first().items():
            if v in sim.index and ctrl in sim.columns:
                sim.loc[v, ctrl] = x
        bad = int((~np.isfinite(sim.to_numpy(dtype=float))).sum())
        if want.empty or bad:
            raise ValueError(f"Table {table} {metric}: {bad} published cell(s) without a value")
        return sim
