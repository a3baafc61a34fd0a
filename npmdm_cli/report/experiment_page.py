"""The page of one experiment (``<experiment>/report.md`` / ``report.html``) as blocks.

Blocks are those of :mod:`npmdm_cli.report.render`. The page holds the experiment's facts
(config, provenance, runs, swept keys, metric window), its metric tables, the thesis-layout
tables and the comparison with the published values, the error plots and the time traces.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.analysis.labels import key_label, metric_label
from npmdm_cli.analysis.metrics import METRIC_TITLES
from npmdm_cli.analysis.recovery import RECOVERY_TITLES
from npmdm_cli.published.compare import COLUMNS as COMPARISON_COLUMNS
from npmdm_cli.published.compare import row_keys, table_row_headers
from npmdm_cli.published.verdicts import within
from npmdm_cli.report.tables import fmt, fmt_key, frame_table, window_text

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

__all__ = ["config_info", "experiment_page", "headline", "provenance", "read_comparison"]

_METRIC_TITLES = tuple(METRIC_TITLES.items())
_FIGURE_CAPTIONS = {
    "error.png": "tracking error e(t), shaded over the metric window",
    "weights.png": "adaptive weights |W_i(t)|",
    "control.png": "control signals u, u_n, u_ad, u_dob",
    "adaptive_terms.png": "adaptive terms W_i phi_i",
    "uncertainty.png": "ideal vs estimated matched uncertainty",
}
_MAX_FAILED_ROWS = 50


def config_info(manifest: dict) -> tuple[str | None, str | None]:
    """The config's description and the thesis table(s) it reproduces (or None)."""
    cfg = manifest.get("resolved_config") or {}
    table = manifest.get("table") or cfg.get("table")
    return cfg.get("description"), (str(table) if table else None)


def provenance(manifest: dict) -> str:
    """One line: npmdm version, git revision (dirty or not) or where the code came from,
    start and finish times."""
    rev = manifest.get("git_revision")
    dirty = manifest.get("git_dirty")
    if rev:
        git = f"git {str(rev)[:12]}" + (" (dirty)" if dirty else "")
    else:  # an installed package says so (code_source); an older manifest recorded nothing
        git = str(manifest.get("code_source") or "git unknown")
    return (
        f"npmdm {manifest.get('npmdm', 'unknown')}, {git}, "
        f"started {manifest.get('started', 'unknown')}, "
        f"finished {manifest.get('finished', 'unknown')}"
    )


def read_comparison(results_dir: Path) -> pd.DataFrame | None:
    """``comparison.csv`` of an experiment, None if absent or empty."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    path = results_dir / "comparison.csv"
    if not path.is_file():
        return None
    try:
        frame = pd.read_csv(path, dtype={"row": str})
    except (pd.errors.EmptyDataError, ValueError):
        return None
    return frame if len(frame) else None


def comparison_table(frame: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Every cell of a comparison: published, simulated and their ratio, labelled for a
    reader (the row header with its unit, metrics as "RMSE (nm)", swept keys with units).

    The rows are headed by their table's row header ("amplitude (µm)") when the cells are
    of tables sharing one, else "row (as printed)"; ``row_value`` (the row's SI value, as
    the run set it) is headed by its key's label ("amplitude (m) as run"), and left out
    when rows are controllers.
    """
    tables = sorted({int(t) for t in frame["table"]})
    heads = {table_row_headers().get(t, "row") for t in tables}
    keys = {row_keys().get(t, "") for t in tables}
    row_head = heads.pop() if len(heads) == 1 else "row (as printed)"
    if row_head == "controller":  # beside the controller column, which is the config's label
        row_head = "controller (as printed)"
    key = keys.pop() if len(keys) == 1 else None
    extra = [c for c in frame.columns if c not in COMPARISON_COLUMNS and c != "row_value"]
    show_value = "row_value" in frame.columns and key != ""
    header = ["table", row_head, "controller", "metric", "published (nm)", "simulated (nm)"]
    header += ["ratio simulated / published"]
    if show_value:
        header.append(f"{key_label(key)} as run" if key else "row value as run (SI units)")
    header += [key_label(c) for c in extra]
    rows = []
    for d in frame.to_dict("records"):
        ratio = float(d["ratio"])
        row = [str(d["table"]), str(d["row"]), str(d["controller"]), metric_label(d["metric"])]
        row += [fmt(d["published"]), fmt(d["simulated"])]
        row.append("–" if not np.isfinite(ratio) else f"{ratio:.2f}")
        if show_value:
            row.append(fmt_key(d["row_value"]))
        rows.append([*row, *(fmt_key(d[c]) for c in extra)])
    return header, rows


def ratio_span(r: pd.Series) -> str:
    """Ratios as "median (min–max, n=count; k within x1.5)", the one value, or "–".

    A median is never shown without the share of cells within x1.5 beside it
    (:mod:`npmdm_cli.published.verdicts`).
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    r = pd.to_numeric(r, errors="coerce")
    r = r[np.isfinite(r)]
    if r.empty:
        return "–"
    inside = int(within(r.to_numpy(dtype=float), 1.5).sum())
    if len(r) == 1:
        return f"{r.iloc[0]:.3g} ({'within' if inside else 'outside'} x1.5)"
    return f"{r.median():.3g} ({r.min():.3g}–{r.max():.3g}, n={len(r)}; {inside} within x1.5)"


def headline(frame: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Per controller and metric: the ratio simulated / published (median, range, count)."""
    found = list(dict.fromkeys(frame["metric"]))
    metrics = [m for m, _ in _METRIC_TITLES if m in found] + [
        m for m in found if m not in {k for k, _ in _METRIC_TITLES}
    ]
    by = {key: g["ratio"] for key, g in frame.groupby(["controller", "metric"], sort=False)}
    empty = frame["ratio"].iloc[:0]
    rows = [
        [str(c), *(ratio_span(by.get((c, m), empty)) for m in metrics)]
        for c in dict.fromkeys(frame["controller"])
    ]
    return ["controller", *(f"{metric_label(m)}: simulated / published" for m in metrics)], rows


def thesis_tables(results_dir: Path, caption: str) -> list[tuple]:
    """The simulated thesis-layout tables (``tables/tableNN_*.csv``), captioned."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    blocks: list[tuple] = []
    heads = table_row_headers()
    for path in sorted((results_dir / "tables").glob("table[0-9][0-9]_*.csv")):
        if path.stem.endswith("_published"):
            continue
        t = pd.read_csv(path, index_col=0)
        num, what = int(path.stem[5:7]), path.stem[8:]
        t.index.name = None
        header, rows = frame_table(t)
        header[0] = heads.get(num, header[0])
        metric = metric_label("max_error_nm" if what == "max_error" else f"{what}_nm")
        text = f"Table {num}: {metric}, simulated; {caption}"
        blocks.append(("table", header, rows, {"caption": text}))
    return blocks


def _trace_blocks(results_dir: Path, trace_pngs: list[Path], window: str) -> list[tuple]:
    """The trace figures, one collapsible section per scenario (the first one open), each
    captioned with the metric ``window`` (:func:`npmdm_cli.report.tables.window_text`)."""
    blocks: list[tuple] = []
    if not trace_pngs:
        blocks.append(("p", "No traces saved (rerun with `npmdm run --save-traces`)."))
    else:
        from npmdm_cli.report.traces import trace_scenarios  # late: pandas, matplotlib

        labels = {sc.slug: sc.label for sc in trace_scenarios(results_dir)}
        by_slug: dict[str, list[Path]] = {}
        for png in trace_pngs:
            by_slug.setdefault(png.parent.name, []).append(png)
        for i, (slug, pngs) in enumerate(by_slug.items()):
            blocks.append(("open", f"Scenario: {labels.get(slug, slug)}", i == 0))
            for png in pngs:
                caption = _FIGURE_CAPTIONS.get(png.name, png.stem)
                text = f"{labels.get(slug, slug)}: {caption}; {window}"
                blocks.append(("img", png, text))
            blocks.append(("close",))
    return blocks


def experiment_page(
    results_dir: Path,
    runs: pd.DataFrame,
    manifest: dict,
    tables: dict[str, pd.DataFrame],
    trace_pngs: list[Path],
) -> tuple[str, list[tuple]]:
    """The page ``(title, blocks)`` of one experiment (:mod:`npmdm_cli.report.render`)."""
    name = str(manifest.get("experiment", results_dir.name))
    description, table = config_info(manifest)
    controllers = [str(c) for c in manifest.get("controllers", [])]
    failed = runs[runs["status"] != "ok"]
    window = window_text(manifest)
    blocks: list[tuple] = [("h", 1, name)]
    if description:
        blocks.append(("p", description))
    facts = []
    if table:
        facts.append(f"Reproduces thesis Table {table}")
    if manifest.get("config_path"):
        over = manifest.get("overrides") or []
        facts.append(
            f"Config `{manifest['config_path']}`"
            + (f" with `--set {' '.join(map(str, over))}`" if over else "")
        )
    facts.append(f"Provenance: {provenance(manifest)}")
    facts.append(
        f"Runs: {len(runs)}, failed: {len(failed)}; controllers: "
        + ", ".join(f"`{c}`" for c in controllers or runs["controller"].drop_duplicates())
    )
    sweep_keys = list(manifest.get("sweep_keys", []))
    facts.append(
        "Swept: " + ", ".join(f"{key_label(k)}, `{k}`" for k in sweep_keys)
        if sweep_keys
        else "Swept: nothing"
    )
    facts.append(window[0].upper() + window[1:])
    blocks.append(("ul", facts))
    if len(failed):
        blocks.append(("h", 2, "Failed runs"))
        rows = [
            [str(r["run_key"]), str(r["controller"]), str(r["reason"])]
            for _, r in failed.head(_MAX_FAILED_ROWS).iterrows()
        ]
        blocks.append(("table", ["run_key", "controller", "reason"], rows))
        if len(failed) > _MAX_FAILED_ROWS:
            blocks.append(("p", f"... and {len(failed) - _MAX_FAILED_ROWS} more (`runs.csv`)."))
    for metric, title in _METRIC_TITLES:
        blocks.append(("h", 2, title))
        blocks.append(("table", *frame_table(tables[metric]), {"caption": f"{title}; {window}"}))
    for metric, title in RECOVERY_TITLES.items():  # robustness scenarios only
        if metric in tables:
            note = "from the first scenario event (analysis.recovery)"
            blocks.append(("h", 2, title))
            blocks.append(("table", *frame_table(tables[metric]), {"caption": f"{title}; {note}"}))
    comparison = read_comparison(results_dir)
    if comparison is not None:
        blocks.append(("h", 2, "Simulated against published"))
        blocks.extend(thesis_tables(results_dir, window))
        blocks.append(("p", "Ratio simulated / published per controller (`comparison.csv`):"))
        blocks.append(("table", *headline(comparison), {"caption": window}))
        blocks.append(("table", *comparison_table(comparison), {"caption": window}))
        if (results_dir / "plots" / "published.png").is_file():
            caption = f"{name}: simulated vs thesis; {window}"
            blocks.append(("img", results_dir / "plots" / "published.png", caption))
    blocks.append(("h", 2, "Error metrics"))
    caption = f"{name}: max error and RMSE; {window}"
    blocks.append(("img", results_dir / "plots" / "errors.png", caption))
    blocks.append(("h", 2, "Time traces"))
    blocks.extend(_trace_blocks(results_dir, trace_pngs, window))
    return f"npmdm report: {name}", blocks
