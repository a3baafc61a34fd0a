"""Simulated against published: one row per published cell an experiment reproduces.

An experiment names the thesis tables it reproduces in its config (``table: "4, 5"``).
Each published cell (``npmdm_cli/thesis/data/published.csv``) is matched to the runs of the same
controller preset and, where the table's rows vary a config key (``row_key``), to the runs
whose swept value of that key equals the row's value. Other swept keys (a sensitivity
study, say) are kept as extra columns, so one published cell may meet several runs.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.thesis.published import load_published

COLUMNS = ["table", "row", "controller", "metric", "published", "simulated", "ratio"]


def parse_tables(spec: str | None) -> list[int]:
    """``"4, 5"`` -> ``[4, 5]``; None or empty -> ``[]``."""
    return [int(x) for x in re.findall(r"\d+", spec or "")]


def compare(runs: pd.DataFrame, tables: list[int], sweep_keys: list[str]) -> pd.DataFrame:
    """Rows ``table, row, controller, metric, published, simulated, ratio`` (+ other swept keys).

    ``ratio = simulated / published``; cells without a matching ok run get NaN.
    """
    pub = load_published()
    pub = pub[pub["table"].isin(tables)]
    ok = runs[runs["status"] == "ok"]
    swept_row_keys = {t: bool(set(g["row_key"]) & set(sweep_keys)) for t, g in pub.groupby("table")}
    out = []
    for _, cell in pub.iterrows():
        sel = ok[ok["preset"] == cell["controller"]]
        key = cell["row_key"]
        if not key and swept_row_keys[cell["table"]]:
            continue  # e.g. Table 16's multi-step row in the double-step sweep
        extra_keys = [k for k in sweep_keys if k != key]
        if key:
            if key not in sel.columns:
                continue
            sel = sel[np.isclose(sel[key].astype(float), float(cell["row_value"]), rtol=1e-9)]
        base = {
            "table": int(cell["table"]),
            "row": cell["row_label"],
            "controller": cell["controller"],
            "metric": cell["metric"],
            "published": float(cell["value"]),
        }
        row_value = float(cell["row_value"]) if key else np.nan
        if sel.empty:
            out.append({**base, "simulated": np.nan, "ratio": np.nan, "row_value": row_value})
            continue
        for _, run in sel.iterrows():
            sim = float(run[cell["metric"]])
            out.append(
                {
                    **base,
                    "simulated": sim,
                    "ratio": sim / base["published"] if base["published"] else np.nan,
                    "row_value": row_value,
                    **{k: run[k] for k in extra_keys},
                }
            )
    frame = pd.DataFrame(out)
    if frame.empty:
        return pd.DataFrame(columns=COLUMNS)
    rest = [c for c in frame.columns if c not in COLUMNS]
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
    pub = load_published()
    written: list[Path] = []
    if frame.empty:
        return written
    tables_dir.mkdir(parents=True, exist_ok=True)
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
            t.index.name = "row"
            t.to_csv(path, float_format="%.6g")
            written.append(path)
    return written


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
    for _, r in frame.iterrows():
        lines.append(
            f"| {r['table']} | {r['row']} | {r['controller']} | {r['metric']} | "
            f"{r['published']:.4g} | {r['simulated']:.4g} | {r['ratio']:.2f} |"
        )
    return "\n".join(lines)
