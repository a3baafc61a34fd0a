"""An experiment's results as tables laid out like the thesis's Tables 4 and 5.

Reads the ``runs.csv`` and ``manifest.json`` that ``npmdm run`` writes and builds one
table per metric of :data:`TABLE_METRICS`: one row per swept value, ascending (the index
is named by the swept key; with several swept keys one index column per key; with none a
single row "-"; pages label the keys with units, :mod:`npmdm_cli.analysis.labels`), one column per controller in manifest order, cells in nm. Runs that did
not finish "ok" leave an empty cell.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.analysis.labels import key_label, metric_label
from npmdm_cli.analysis.recovery import RECOVERY_COLUMNS
from npmdm_cli.study.records import MAX_RECORD_BYTES, atomic_write_text, read_bounded, record_path

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

__all__ = [
    "TABLE_METRICS",
    "fmt",
    "fmt_key",
    "frame_table",
    "load_results",
    "manifest_window",
    "metric_table",
    "records_mismatch",
    "window_span",
    "window_text",
    "write_tables",
    "write_tables_readme",
]

TABLE_METRICS: tuple[str, ...] = (
    "max_error_nm",
    "rmse_nm",
    "p95_abs_error_nm",
    "p99_abs_error_nm",
)
"""Metrics written as one table each."""

_REQUIRED_COLUMNS = ("run_key", "controller", "status", "reason")
NO_SWEEP_LABEL = "-"


def load_results(results_dir: Path) -> tuple[pd.DataFrame, dict]:
    """``runs.csv`` and ``manifest.json`` of an ``npmdm run`` output, checked.

    Raises
    ------
    FileNotFoundError
        If either file is missing.
    ValueError
        If ``runs.csv`` lacks a required, swept or table-metric column, two runs share
        the same swept values and controller, or it does not match the records under
        ``runs/`` (:func:`records_mismatch`).
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    runs_path, manifest_path = results_dir / "runs.csv", results_dir / "manifest.json"
    for path in (runs_path, manifest_path):
        if not path.is_file():
            raise FileNotFoundError(f"{path} not found (is {results_dir} an `npmdm run` output?)")
    manifest = json.loads(manifest_path.read_text())
    runs = pd.read_csv(
        runs_path, dtype={"run_key": str, "controller": str, "status": str, "reason": str}
    )
    sweep_keys = list(manifest.get("sweep_keys", []))
    missing = [c for c in (*_REQUIRED_COLUMNS, *sweep_keys, *TABLE_METRICS) if c not in runs]
    if missing:
        raise ValueError(f"{runs_path} lacks column(s) {missing}")
    runs["reason"] = runs["reason"].fillna("").astype(str)
    mismatch = records_mismatch(results_dir, runs)
    if mismatch:
        raise ValueError(
            f"{runs_path} does not match its records: {mismatch}; it was edited or is "
            "stale (rerun `npmdm run` with the same config to rebuild it)"
        )
    dup = runs.duplicated([*sweep_keys, "controller"], keep=False)
    if dup.any():
        raise ValueError(
            f"{runs_path}: several runs share swept values and controller "
            f"(run_key {runs.loc[dup, 'run_key'].tolist()}); a table cell would be ambiguous"
        )
    return runs, manifest


#: Relative tolerance of a runs.csv number against its record (runs.csv keeps 10 digits).
CSV_RTOL = 1e-9


def records_mismatch(results_dir: Path, runs: pd.DataFrame) -> str | None:
    """The first cell of ``runs`` that differs from its record ``runs/<run_key>.json``.

    Every column a record also holds is compared (status, reason, controller, swept
    values, metrics): numbers to :data:`CSV_RTOL`, the rest as text. None when every row
    has its record and agrees with it, or when there is no ``runs/`` folder (a measured
    log's results). A record that cannot be read as JSON counts as missing.
    """
    records_dir = Path(results_dir) / "runs"
    if not records_dir.is_dir():
        return None
    columns = [str(c) for c in runs.columns]
    for i, values in enumerate(runs.itertuples(index=False, name=None), start=2):
        row = dict(zip(columns, values, strict=True))
        key = str(row["run_key"])
        where = f"line {i} (run {key})"
        try:
            data = read_bounded(record_path(records_dir, key), MAX_RECORD_BYTES)
            rec = json.loads(data) if data is not None else None
        except (OSError, ValueError):
            rec = None
        if not isinstance(rec, dict):
            return f"{where} has no readable record"
        for c in columns:
            if c in rec and not _same(row[c], rec[c]):
                return f"{where}: {c} = {row[c]!r}, its record says {rec[c]!r}"
    return None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except (TypeError, ValueError):
        return False
    return True


def _same(cell, value) -> bool:
    """A runs.csv cell (as pandas read it) equals the record's value."""
    if value is None or isinstance(value, int | float) and not isinstance(value, bool):
        try:
            a, b = float(cell), float("nan") if value is None else float(value)
        except (TypeError, ValueError):
            return False
        return bool(np.isnan(a) and np.isnan(b) or np.isclose(a, b, rtol=CSV_RTOL, atol=0))
    if isinstance(cell, float) and np.isnan(cell):
        cell = ""  # an empty text cell
    elif isinstance(cell, int | float | np.number) and not isinstance(cell, bool):
        return _same(cell, float(value)) if _is_number(value) else False  # a seed, read as int
    return str(cell) == str(value)


def metric_table(
    runs: pd.DataFrame, metric: str, sweep_keys: list[str], controllers: list[str]
) -> pd.DataFrame:
    """One metric: rows the swept values (ascending), columns the controllers."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    df = runs.assign(_value=runs[metric].where(runs["status"] == "ok"))
    if not sweep_keys:
        df = df.assign(sweep=NO_SWEEP_LABEL)
    keys = sweep_keys or ["sweep"]
    table = df.pivot_table(
        index=keys, columns="controller", values="_value", aggfunc="first", dropna=False
    )
    if len(keys) > 1:
        # dropna=False spans the Cartesian product of the keys; keep only the combinations
        # that were run (a zip sweep has one combination per value, not the product).
        table = table[table.index.isin(pd.MultiIndex.from_frame(df[keys]).unique())]
    # Rows sorted by swept value (pivot_table's order; runs.csv may be in completion
    # order), controllers in manifest order, then any controller the manifest omits.
    extra = [c for c in df["controller"].drop_duplicates() if c not in controllers]
    table = table.reindex(columns=[*controllers, *extra])
    table.columns.name = None
    return table


def write_tables(
    results_dir: Path, runs: pd.DataFrame, manifest: dict
) -> tuple[dict[str, pd.DataFrame], list[Path]]:
    """Write ``tables/<metric>.csv`` and ``tables/failed.csv`` (if any run failed).

    A stale ``failed.csv`` is removed when every run is "ok". Returns the tables and the
    paths written.
    """
    sweep_keys = list(manifest.get("sweep_keys", []))
    controllers = [str(c) for c in manifest.get("controllers", [])]
    tables_dir = results_dir / "tables"
    tables_dir.mkdir(exist_ok=True)
    written: list[Path] = []
    recovery = [m for m in RECOVERY_COLUMNS if m in runs]  # scenario runs only
    tables = {
        m: metric_table(runs, m, sweep_keys, controllers) for m in (*TABLE_METRICS, *recovery)
    }
    for metric, table in tables.items():
        path = tables_dir / f"{metric}.csv"
        atomic_write_text(path, table.to_csv(na_rep=""), False)
        written.append(path)
    failed = runs.loc[runs["status"] != "ok", ["run_key", "controller", "reason"]]
    failed_path = tables_dir / "failed.csv"
    if len(failed):
        atomic_write_text(failed_path, failed.to_csv(index=False), False)
        written.append(failed_path)
    else:
        failed_path.unlink(missing_ok=True)
    return tables, written


def manifest_window(manifest: dict) -> tuple[float, float | None] | None:
    """The metric window ``(t0, t1)`` the manifest's resolved config records (None: none)."""
    cfg = manifest.get("resolved_config") or {}
    window = (cfg.get("metrics") or {}).get("window_s")
    if not window:
        return None
    t1 = window[1] if len(window) > 1 else None
    return float(window[0]), None if t1 is None else float(t1)


def window_text(manifest: dict) -> str:
    """The metric window of an experiment in words, for captions ("t from 1 s to the end")."""
    window = manifest_window(manifest)
    if window is None:
        return "metric window: not recorded"
    t0, t1 = window
    end = "the end of the run" if t1 is None else f"{t1:g} s"
    return f"metric window: t from {t0:g} s to {end}"


def window_span(window) -> str:
    """A metric window in short, for figure titles: ``"t ≥ 1 s"``, ``"1 s ≤ t ≤ 3 s"``.

    Examples
    --------
    >>> window_span((1.0, None))
    't ≥ 1 s'
    >>> window_span((0.5, 3.0))
    '0.5 s ≤ t ≤ 3 s'
    >>> window_span(None)
    'not recorded'
    """
    if not window:
        return "not recorded"
    t0, t1 = float(window[0]), window[1] if len(window) > 1 else None
    if t1 is None:
        return f"t \u2265 {t0:g} s"
    return f"{t0:g} s \u2264 t \u2264 {float(t1):g} s"


def fmt(v) -> str:
    """A table cell: 4 significant digits, "–" for missing."""
    if v is None:
        return "–"
    if isinstance(v, float | np.floating):
        return "–" if not np.isfinite(v) else f"{float(v):.4g}"
    return str(v)


def fmt_key(v) -> str:
    """A swept value: enough digits to tell neighbouring sweep points apart."""
    if isinstance(v, float | np.floating) and np.isfinite(v):
        return f"{float(v):.6g}"
    return fmt(v)


def frame_table(table: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a metric table (index columns first, swept keys as labels)."""
    names = [key_label(n) if n is not None else "" for n in table.index.names]
    header = [*names, *[str(c) for c in table.columns]]
    rows = []
    for idx, values in zip(table.index, table.to_numpy(), strict=True):
        idx = idx if isinstance(idx, tuple) else (idx,)
        rows.append([*(fmt_key(i) for i in idx), *(fmt(v) for v in values)])
    return header, rows


def write_tables_readme(results_dir: Path, manifest: dict, paths: list[Path]) -> Path:
    """Write ``tables/README.md``: what each CSV of ``paths`` holds, its units and window.

    The CSVs stay plain tables (``pandas.read_csv(path, index_col=0)``): their column names
    are machine-readable and carry their unit (the swept key's SI suffix,
    ``reference.amplitude_m``; a thesis table's printed unit, ``amplitude_um``), the cells
    are in their metric's unit (nm for the errors), and this file states the metric window
    they were computed over.
    """
    name = str(manifest.get("experiment", results_dir.name))
    lines = [
        f"# tables/ of {name}",
        "",
        f"Every metric below is over the {window_text(manifest)} "
        "(`runs.csv`: `window_start_s`, `window_end_s` per run; empty end: the run's end).",
        "Cells in the unit of their metric (below; nm for the errors); the first column (its "
        "name carries its unit) is the row: the swept value in SI units, or a thesis "
        "table's row as printed.",
        "",
        "| file | holds |",
        "|---|---|",
    ]
    for p in paths:
        if p.suffix != ".csv" or p.parent.name != "tables":
            continue
        stem = p.stem
        if stem == "failed":
            what = "the runs that did not finish ok: run_key, controller, reason"
        elif stem.startswith("table") and stem[5:7].isdigit():
            short = stem[8:].removesuffix("_published")
            metric = metric_label("max_error_nm" if short == "max_error" else f"{short}_nm")
            how = "as printed in the thesis" if stem.endswith("_published") else "simulated"
            what = f"Table {int(stem[5:7])}: {metric}, {how}, in the thesis's layout"
        else:
            what = f"{metric_label(stem)} per swept value (rows) and controller (columns)"
        lines.append(f"| `{p.name}` | {what} |")
    path = results_dir / "tables" / "README.md"
    atomic_write_text(path, "\n".join(lines) + "\n", False)
    return path
