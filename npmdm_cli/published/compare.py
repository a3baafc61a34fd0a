"""Simulated against published: one row per published cell an experiment reproduces.

An experiment names the thesis tables it reproduces in its config (``table: "4, 5"``).
Each published cell (``npmdm_cli/published/data/published.csv``) is matched to the runs of the same
controller preset and, where the table's rows vary a config key (``row_key``), to the runs
whose swept value of that key equals the row's value. Other swept keys (a sensitivity
study, say) are kept as extra columns, so one published cell may meet several runs.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.analysis.labels import column_name, printed_scale, row_header
from npmdm_cli.published.tables import load_published

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

COLUMNS = ["table", "row", "controller", "metric", "published", "simulated", "ratio"]


def parse_tables(spec: str | None) -> list[int]:
    """``"4, 5"`` -> ``[4, 5]``; None or empty -> ``[]``."""
    return [int(x) for x in re.findall(r"\d+", spec or "")]


def _kept_cells(pub: pd.DataFrame, runs: pd.DataFrame, sweep_keys: list[str]) -> pd.DataFrame:
    """The published cells a comparison has a row for, numbered ``_cell`` in printed order.

    A cell whose table's rows vary a config key is kept if ``runs`` has that key's column;
    a keyless cell (rows are controllers) is dropped when its table's other rows are swept
    (e.g. Table 16's multi-step row in the double-step sweep).
    """
    swept = {t: bool(set(g["row_key"]) & set(sweep_keys)) for t, g in pub.groupby("table")}
    keep = [
        (k in runs.columns) if k else not swept[t]
        for t, k in zip(pub["table"], pub["row_key"], strict=True)
    ]
    return pub.assign(_cell=np.arange(len(pub)))[keep]


def _matches(cells: pd.DataFrame, ok: pd.DataFrame, key: str) -> pd.DataFrame:
    """Every (cell, ok run) pair of the same preset whose swept ``key`` equals the row value.

    The run's columns are prefixed ``r:``; ``np.isclose(run, row_value, rtol=1e-9)`` matches.
    """
    runs = ok.add_prefix("r:").assign(_run=np.arange(len(ok)))
    pairs = cells.merge(runs, left_on="controller", right_on="r:preset", how="inner")
    if key:
        hit = np.isclose(
            pairs[f"r:{key}"].astype(float), pairs["row_value"].astype(float), rtol=1e-9
        )
        pairs = pairs[hit]
    return pairs


def compare(runs: pd.DataFrame, tables: list[int], sweep_keys: list[str]) -> pd.DataFrame:
    """Rows ``table, row, controller, metric, published, simulated, ratio`` (+ other swept keys).

    ``ratio = simulated / published``; cells without a matching ok run get NaN. Cells are in
    the published order, and the runs matching one cell in the order of ``runs``. Besides
    :data:`COLUMNS`: ``row_value`` (the row's value of its key, NaN when rows are
    controllers), then the swept keys other than the row's key, with the matched run's value.
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    pub = load_published()
    pub = pub[pub["table"].isin(tables)]
    ok = runs[runs["status"] == "ok"]
    cells = _kept_cells(pub, runs, sweep_keys)
    if cells.empty:
        return pd.DataFrame(columns=COLUMNS)
    parts, extras_order = [], []
    for key, group in cells.groupby("row_key", sort=False):
        pairs = _matches(group, ok, key)
        extra = [k for k in sweep_keys if k != key]
        if len(pairs):
            extras_order.append((int(pairs["_cell"].min()), extra))
        sim = np.full(len(pairs), np.nan)
        for metric in pairs["metric"].unique():
            at = (pairs["metric"] == metric).to_numpy()
            sim[at] = pairs.loc[at, f"r:{metric}"].astype(float).to_numpy()
        matched = pairs[["_cell", "_run"]].assign(
            simulated=sim, **{k: pairs[f"r:{k}"].to_numpy() for k in extra}
        )
        missing = group.loc[~group["_cell"].isin(pairs["_cell"]), ["_cell"]]
        parts += [matched, missing.assign(_run=-1, simulated=np.nan)]
    rows = pd.concat([p for p in parts if len(p)], ignore_index=True)
    rows = rows.sort_values(["_cell", "_run"], kind="stable", ignore_index=True)
    cell = cells.set_index("_cell").loc[rows["_cell"]].reset_index(drop=True)
    published = cell["value"].astype(float).to_numpy()
    simulated = rows["simulated"].to_numpy(dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(published != 0, simulated / published, np.nan)
    frame = pd.DataFrame(
        {
            "table": cell["table"].astype(int).to_numpy(),
            "row": cell["row_label"].to_numpy(),
            "controller": cell["controller"].to_numpy(),
            "metric": cell["metric"].to_numpy(),
            "published": published,
            "simulated": simulated,
            "ratio": ratio,
            "row_value": np.where(cell["row_key"] != "", cell["row_value"].astype(float), np.nan),
        }
    )
    rest = ["row_value"]  # then the extra keys, in the order a row first holds them
    for _, extra in sorted(extras_order, key=lambda e: e[0]):
        rest += [k for k in extra if k not in rest and k not in COLUMNS]
    for k in rest[1:]:
        frame[k] = rows[k].to_numpy() if k in rows else np.nan
    return frame[COLUMNS + rest]


def write_comparison(
    results_dir: Path, runs: pd.DataFrame, manifest: dict
) -> tuple[pd.DataFrame | None, list[Path]]:
    """Write ``comparison.csv`` and the thesis-layout tables when the experiment names tables.

    Returns the comparison (None if the experiment names no table) and the paths written;
    the figure ``plots/published.png`` is drawn by :mod:`npmdm_cli.report.plots`.
    """
    tables = parse_tables(manifest.get("table"))
    if not tables:
        return None, []
    frame = compare(runs, tables, list(manifest.get("sweep_keys", [])))
    path = Path(results_dir) / "comparison.csv"
    frame.to_csv(path, index=False, float_format="%.6g")
    return frame, [path, *write_thesis_tables(Path(results_dir) / "tables", frame)]


def write_thesis_tables(tables_dir: Path, frame: pd.DataFrame) -> list[Path]:
    """Simulated values in the thesis's layout, one CSV per published table.

    ``tables/table04_max_error.csv``, ``tables/table05_rmse.csv``, ...: rows and columns
    labelled as printed (rows in the printed order), cells simulated; a twin
    ``..._published.csv`` holds the printed values for a side-by-side read.
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    pub = load_published()
    written: list[Path] = []
    if frame.empty:
        return written
    tables_dir.mkdir(parents=True, exist_ok=True)
    headers = table_row_headers(pub)
    for (table, metric), cells in pub.groupby(["table", "metric"], sort=True):
        sim = frame[(frame["table"] == table) & (frame["metric"] == metric)]
        if sim.empty or sim["simulated"].isna().all():
            continue
        sim = sim.drop_duplicates(["row", "controller"])
        rows = list(dict.fromkeys(cells["row_label"]))
        if (cells["row_key"] == "").all():  # rows are controllers (Tables 2, 3, 13)
            col = cells["column_label"].iloc[0]
            sim_t = pd.DataFrame(
                {col: [sim.set_index("row")["simulated"].get(r) for r in rows]}, index=rows
            )
            pub_t = pd.DataFrame(
                {col: [cells.set_index("row_label")["value"].get(r) for r in rows]}, index=rows
            )
        else:
            cols = list(dict.fromkeys(cells["column_label"]))
            name_of = dict(zip(cells["column_label"], cells["controller"], strict=False))
            lookup = sim.set_index(["row", "controller"])["simulated"]
            sim_t = pd.DataFrame(
                [[lookup.get((r, name_of[c])) for c in cols] for r in rows],
                index=rows,
                columns=cols,
            )
            pub_t = cells.pivot_table(
                index="row_label", columns="column_label", values="value", aggfunc="first"
            ).reindex(index=rows, columns=cols)
        short = "max_error" if metric == "max_error_nm" else "rmse"
        stem = f"table{int(table):02d}_{short}"
        for suffix, t in (("", sim_t), ("_published", pub_t)):
            path = tables_dir / f"{stem}{suffix}.csv"
            t.index.name = column_name(headers[int(table)])
            t.to_csv(path, float_format="%.6g")
            written.append(path)
    return written


def table_row_headers(pub: pd.DataFrame | None = None) -> dict[int, str]:
    """Published table -> the header of its rows, with the unit they are printed in.

    ``"amplitude (µm)"`` for Table 4 (printed 0.05 ... 5000), ``"frequency (Hz)"`` for
    Tables 6-9, ``"v max (mm/s)"`` for Tables 18-19, the quantity alone where the labels carry
    their units (Tables 14-17: "100 nm", "1 mm") and ``"controller"`` for Tables 2, 3, 13
    (:func:`npmdm_cli.analysis.labels.row_header`). ``pub``: :func:`load_published` if the
    caller has it.
    """
    pub = load_published() if pub is None else pub
    out = {}
    for table, cells in pub.groupby("table", sort=True):
        key = str(cells["row_key"].iloc[0])
        rows = cells.drop_duplicates("row_label")
        scale = printed_scale(list(rows["row_label"]), list(rows["row_value"])) if key else None
        out[int(table)] = row_header(key, scale)
    return out


def row_keys() -> dict[int, str]:
    """Thesis table -> the config key its rows vary (tables whose rows are values)."""
    pub = load_published()
    keyed = pub[pub["row_key"] != ""]
    return {int(t): str(g["row_key"].iloc[0]) for t, g in keyed.groupby("table")}


def markdown(frame: pd.DataFrame) -> str:
    """A compact Markdown table of a comparison (for README and report.md)."""
    lines = [
        "| table | row | controller | metric | published | simulated | ratio |",
        "|" + "---|" * 7,
    ]
    for table, row, controller, metric, pub, sim, ratio in frame[COLUMNS].itertuples(
        index=False, name=None
    ):
        lines.append(
            f"| {table} | {row} | {controller} | {metric} | {pub:.4g} | {sim:.4g} | {ratio:.2f} |"
        )
    return "\n".join(lines)
