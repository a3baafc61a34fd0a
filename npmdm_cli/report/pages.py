"""Tables and plots of an experiment's results, laid out like the thesis's tables.

``npmdm run`` writes one directory per experiment::

    <results_dir>/
        runs.csv        one row per run: run_key, controller, status ("ok"/"failed"),
                        reason, one column per swept key (dotted path, e.g.
                        "reference.amplitude_m") and the metric columns of
                        npmdm_cli.analysis.metrics.METRIC_COLUMNS
        manifest.json   {"experiment": ..., "sweep_keys": [...], "controllers": [...]}

:func:`report_experiment` adds::

        tables/<metric>.csv   for max_error_nm, rmse_nm, p95_abs_error_nm, p99_abs_error_nm
        tables/failed.csv     run_key, controller, reason of the runs not "ok" (only if any)
        plots/errors.png      max error and RMSE against the first swept key
        plots/traces/<scenario>/*.png   time traces, if the run kept traces/ (npmdm_cli.report.traces)
        comparison.csv        simulated against published, if the config names thesis tables
        report.md             everything above on one page, images linked relatively
        report.html           the same page self-contained: images as base64 data URIs

:func:`report_all` also writes ``report.md`` and ``report.html`` in the results root: an
index of the experiments with their headline comparison and error plots.

Each table has the layout of the thesis's Table 4 (maximum error) and Table 5 (RMSE):
one row per swept value, ascending (the index is named by the swept key; with several swept keys one
index column per key; with none a single row "-"), one column per controller in manifest
order, cells in nm. Runs that did not finish "ok" leave an empty cell.
"""

from __future__ import annotations

import base64
import html
import json
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from npmdm_cli.analysis.metrics import METRIC_LABELS, METRIC_TITLES  # noqa: E402
from npmdm_cli.report import traces as trace_figures  # noqa: E402
from npmdm_cli.thesis.compare import COLUMNS as COMPARISON_COLUMNS  # noqa: E402
from npmdm_cli.thesis.compare import markdown as comparison_markdown  # noqa: E402
from npmdm_cli.thesis.compare import write_comparison  # noqa: E402

__all__ = ["TABLE_METRICS", "report_all", "report_experiment"]

REPORT_PAGES: tuple[str, ...] = ("report.md", "report.html")
"""The pages written beside runs.csv (and, by :func:`report_all`, in the results root)."""

TABLE_METRICS: tuple[str, ...] = (
    "max_error_nm",
    "rmse_nm",
    "p95_abs_error_nm",
    "p99_abs_error_nm",
)
"""Metrics written as one table each."""

_REQUIRED_COLUMNS = ("run_key", "controller", "status", "reason")
_NO_SWEEP_LABEL = "-"
_LOG_SPAN = 20.0
_UNIT_SUFFIXES = {  # longest first: "_m_s" before "_s"
    "_rad_s": "rad/s",
    "_m_s2": "m/s²",
    "_m_s3": "m/s³",
    "_m_s": "m/s",
    "_nm": "nm",
    "_m": "m",
    "_hz": "Hz",
    "_s": "s",
}
_PLOT_METRICS = tuple(METRIC_LABELS.items())


def _load(results_dir: Path) -> tuple[pd.DataFrame, dict]:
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
    dup = runs.duplicated([*sweep_keys, "controller"], keep=False)
    if dup.any():
        raise ValueError(
            f"{runs_path}: several runs share swept values and controller "
            f"(run_key {runs.loc[dup, 'run_key'].tolist()}); a table cell would be ambiguous"
        )
    return runs, manifest


def _table(
    runs: pd.DataFrame, metric: str, sweep_keys: list[str], controllers: list[str]
) -> pd.DataFrame:
    df = runs.assign(_value=runs[metric].where(runs["status"] == "ok"))
    if not sweep_keys:
        df = df.assign(sweep=_NO_SWEEP_LABEL)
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


def _axis_label(key: str) -> str:
    for suffix, unit in _UNIT_SUFFIXES.items():
        if key.endswith(suffix):
            return f"{key} ({unit})"
    return key


def _log_axes(values: np.ndarray) -> bool:
    try:
        x = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return False
    x = x[np.isfinite(x)]
    return x.size > 0 and bool(np.all(x > 0)) and x.max() / x.min() > _LOG_SPAN


def _plot(tables: dict[str, pd.DataFrame], sweep_keys: list[str], title: str, path: Path):
    ncols = 2 if sweep_keys else 1
    fig, axes = plt.subplots(1, ncols, figsize=(5.5 * ncols, 4.2), layout="constrained")
    try:
        if sweep_keys:
            _plot_sweep(axes, tables, sweep_keys)
        else:
            _plot_bars(axes, tables)
        fig.suptitle(title)
        fig.savefig(path, dpi=120)
    finally:
        plt.close(fig)


_MAX_AXES_LEGEND = 8
"""More legend entries than this go into one figure legend below both axes."""


def _plot_sweep(axes, tables: dict[str, pd.DataFrame], sweep_keys: list[str]):
    first, rest = sweep_keys[0], sweep_keys[1:]
    # Keys swept together with the first (a zip sweep: one value per value of the first)
    # label no groups of their own: they would split every line into single points.
    index = tables["max_error_nm"].index.to_frame(index=False)
    rest = [
        k for k in rest if index.groupby(first, dropna=False)[k].nunique(dropna=False).max() > 1
    ]
    x_all = tables["max_error_nm"].index.get_level_values(first)
    log_x = _log_axes(x_all)
    markers = "osd^v<>p*h"
    for ax, (metric, label) in zip(axes, _PLOT_METRICS, strict=True):
        table = tables[metric].reset_index()
        groups = table.groupby(rest, sort=False) if rest else [((), table)]
        for j, (combo, sub) in enumerate(groups):
            combo = combo if isinstance(combo, tuple) else (combo,)
            suffix = ", ".join(f"{k}={v}" for k, v in zip(rest, combo, strict=True))
            for i, controller in enumerate(tables[metric].columns):
                ax.plot(
                    sub[first],
                    sub[controller],
                    marker=markers[j % len(markers)],
                    color=f"C{i % 10}",
                    label=f"{controller} ({suffix})" if suffix else controller,
                )
        y = tables[metric].to_numpy(dtype=float)
        y = y[np.isfinite(y)]
        if log_x:
            ax.set_xscale("log")
            if y.size and np.all(y > 0):
                ax.set_yscale("log")
        ax.set_xlabel(_axis_label(first))
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    if len(labels) <= _MAX_AXES_LEGEND:
        for ax in axes:
            ax.legend(fontsize="small")
    else:
        fig = axes[0].figure
        fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize="small")
        width, height = fig.get_size_inches()
        fig.set_size_inches(width, height + 0.2 * -(-len(labels) // 3))


def _plot_bars(ax, tables: dict[str, pd.DataFrame]):
    controllers = list(tables["max_error_nm"].columns)
    x = np.arange(len(controllers))
    width = 0.8 / len(_PLOT_METRICS)
    for k, (metric, label) in enumerate(_PLOT_METRICS):
        values = tables[metric].iloc[0].to_numpy(dtype=float)
        ax.bar(x + (k - (len(_PLOT_METRICS) - 1) / 2) * width, values, width, label=label)
    ax.set_xticks(x, controllers)
    ax.set_xlabel("controller")
    ax.set_ylabel("error (nm)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend()


def report_experiment(results_dir: Path) -> list[Path]:
    """Write the tables and the error plot of one experiment.

    Parameters
    ----------
    results_dir : pathlib.Path
        Directory written by ``npmdm run``, holding ``runs.csv`` and ``manifest.json``
        (layout in the module docstring).

    Returns
    -------
    list[pathlib.Path]
        The files written: ``tables/<metric>.csv`` for each of :data:`TABLE_METRICS`,
        ``tables/failed.csv`` if any run is not "ok" (a stale one is removed otherwise),
        ``plots/errors.png``, ``comparison.csv`` if the experiment names thesis tables,
        and the trace figures ``plots/traces/<scenario>/*.png`` if ``traces/`` exists.
        The pages ``report.md`` and ``report.html`` (:data:`REPORT_PAGES`) are always
        written too, but not listed (the list holds the data artefacts the pages show).

    Raises
    ------
    FileNotFoundError
        If ``runs.csv`` or ``manifest.json`` is missing.
    ValueError
        If ``runs.csv`` lacks a required, swept or table-metric column, or two runs share
        the same swept values and controller.
    """
    results_dir = Path(results_dir)
    runs, manifest = _load(results_dir)
    sweep_keys = list(manifest.get("sweep_keys", []))
    controllers = [str(c) for c in manifest.get("controllers", [])]
    tables_dir, plots_dir = results_dir / "tables", results_dir / "plots"
    tables_dir.mkdir(exist_ok=True)
    plots_dir.mkdir(exist_ok=True)

    written: list[Path] = []
    tables = {m: _table(runs, m, sweep_keys, controllers) for m in TABLE_METRICS}
    for metric, table in tables.items():
        path = tables_dir / f"{metric}.csv"
        table.to_csv(path, na_rep="")
        written.append(path)

    failed = runs.loc[runs["status"] != "ok", ["run_key", "controller", "reason"]]
    failed_path = tables_dir / "failed.csv"
    if len(failed):
        failed.to_csv(failed_path, index=False)
        written.append(failed_path)
    else:
        failed_path.unlink(missing_ok=True)

    plot_path = plots_dir / "errors.png"
    _plot(tables, sweep_keys, str(manifest.get("experiment", results_dir.name)), plot_path)
    written.append(plot_path)
    if "preset" in runs.columns:
        written.extend(write_comparison(results_dir, runs, manifest))
    trace_pngs = trace_figures.trace_plots(results_dir) if (results_dir / "traces").is_dir() else []
    written.extend(trace_pngs)
    _write_pages(results_dir, _experiment_page(results_dir, runs, manifest, tables, trace_pngs))
    return written


def report_all(results_root: Path) -> list[Path]:
    """Run :func:`report_experiment` on every experiment directory under ``results_root``.

    Parameters
    ----------
    results_root : pathlib.Path
        Directory whose immediate subdirectories are experiment outputs; those containing
        a ``runs.csv`` are reported, in name order.

    Returns
    -------
    list[pathlib.Path]
        All files written, experiment by experiment (as :func:`report_experiment` lists
        them). ``report.md`` and ``report.html`` are also written in ``results_root``: an
        index of every experiment with its headline comparison and its error plots.

    Raises
    ------
    FileNotFoundError
        If no immediate subdirectory of ``results_root`` contains a ``runs.csv``.
    """
    results_root = Path(results_root)
    dirs = (
        sorted(p for p in results_root.iterdir() if (p / "runs.csv").is_file())
        if results_root.is_dir()
        else []
    )
    if not dirs:
        raise FileNotFoundError(
            f"no experiment results under {results_root}: no subdirectory contains a "
            "runs.csv (run `npmdm run` first)"
        )
    written: list[Path] = []
    for d in dirs:
        written.extend(report_experiment(d))
    _write_pages(results_root, _index_page(results_root, dirs))
    return written


# ----- report pages: one document model, rendered to Markdown and to self-contained HTML ---
#
# A page is a list of blocks (tuples): ("h", level, text), ("p", text), ("ul", [text]),
# ("table", header, rows), ("img", path, alt), ("links", [(text, md_href, html_href)]) (one
# line of links: the Markdown page links .md pages, the HTML page .html ones),
# ("open", summary, expanded) ... ("close",) around a collapsible section. Texts may hold
# `code` spans; everything else is literal.

_METRIC_TITLES = tuple(METRIC_TITLES.items())
_FIGURE_CAPTIONS = {
    "error.png": "tracking error e(t)",
    "weights.png": "adaptive weights |W_i(t)|",
    "control.png": "control signals u, u_n, u_ad, u_dob",
    "adaptive_terms.png": "adaptive terms W_i phi_i",
    "uncertainty.png": "ideal vs estimated matched uncertainty",
}
_MAX_FAILED_ROWS = 50
_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;max-width:1250px;margin:1.5em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #ddd;padding-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #eee}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.88em}
th,td{border:1px solid #ccc;padding:.2em .55em;text-align:right;font-variant-numeric:tabular-nums}
th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}
tr:nth-child(even) td{background:#fafafa}
figure{margin:.8em 0}img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{color:#555;font-size:.9em}code{background:#f3f3f3;padding:0 .25em;border-radius:3px}
details{margin:.6em 0}summary{cursor:pointer;font-weight:600;font-size:1.05em}
ul{padding-left:1.4em}
"""


def _fmt(v) -> str:
    if v is None:
        return "–"
    if isinstance(v, float | np.floating):
        return "–" if not np.isfinite(v) else f"{float(v):.4g}"
    return str(v)


def _fmt_key(v) -> str:
    """A swept value: enough digits to tell neighbouring sweep points apart."""
    if isinstance(v, float | np.floating) and np.isfinite(v):
        return f"{float(v):.6g}"
    return _fmt(v)


def _frame_table(table: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a metric table (index columns first)."""
    names = [n if n is not None else "" for n in table.index.names]
    header = [*names, *[str(c) for c in table.columns]]
    rows = []
    for idx, values in zip(table.index, table.to_numpy(), strict=True):
        idx = idx if isinstance(idx, tuple) else (idx,)
        rows.append([*(_fmt_key(i) for i in idx), *(_fmt(v) for v in values)])
    return header, rows


def _parse_md_table(text: str) -> tuple[list[str], list[list[str]]]:
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip().startswith("|")]
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]
    body = [c for c in cells[1:] if not all(set(x) <= set("-: ") for x in c)]
    return cells[0], body


def _md_cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _md_table(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(_md_cell(h) for h in header) + " |"]
    out.append("|" + "|".join("---" for _ in header) + "|")
    out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def _html_text(text: str) -> str:
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(str(text)))


def _rel(path: Path, base: Path) -> str:
    return path.resolve().relative_to(base.resolve()).as_posix()


def _render_md(blocks: list[tuple], base: Path) -> str:
    out: list[str] = []
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append(f"{'#' * b[1]} {b[2]}")
        elif kind == "p":
            out.append(b[1])
        elif kind == "ul":
            out.append("\n".join(f"- {item}" for item in b[1]))
        elif kind == "table":
            out.append(_md_table(b[1], b[2]))
        elif kind == "img":
            out.append(f"![{b[2]}]({_rel(b[1], base)})")
        elif kind == "links":
            out.append(" · ".join(f"[{text}]({href})" for text, href, _ in b[1]))
        elif kind == "open":
            out.append(f"### {b[1]}")
    return "\n\n".join(out) + "\n"


def _render_html(blocks: list[tuple], title: str) -> str:
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
    ]
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append(f"<h{b[1]}>{_html_text(b[2])}</h{b[1]}>")
        elif kind == "p":
            out.append(f"<p>{_html_text(b[1])}</p>")
        elif kind == "ul":
            out.append("<ul>" + "".join(f"<li>{_html_text(i)}</li>" for i in b[1]) + "</ul>")
        elif kind == "table":
            head = "".join(f"<th>{html.escape(str(h))}</th>" for h in b[1])
            body = "".join(
                "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>"
                for row in b[2]
            )
            out.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        elif kind == "img":
            data = base64.b64encode(Path(b[1]).read_bytes()).decode("ascii")
            alt = html.escape(b[2])
            out.append(
                f'<figure><img alt="{alt}" src="data:image/png;base64,{data}">'
                f"<figcaption>{alt}</figcaption></figure>"
            )
        elif kind == "links":
            links = " · ".join(
                f'<a href="{html.escape(href)}">{_html_text(text)}</a>' for text, _, href in b[1]
            )
            out.append(f"<p>{links}</p>")
        elif kind == "open":
            out.append(f"<details{' open' if b[2] else ''}><summary>{_html_text(b[1])}</summary>")
        elif kind == "close":
            out.append("</details>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def _write_pages(directory: Path, page: tuple[str, list[tuple]]) -> list[Path]:
    title, blocks = page
    md_path, html_path = (directory / name for name in REPORT_PAGES)
    md_path.write_text(_render_md(blocks, directory), encoding="utf-8")
    html_path.write_text(_render_html(blocks, title), encoding="utf-8")
    return [md_path, html_path]


def _config_info(manifest: dict) -> tuple[str | None, str | None]:
    cfg = manifest.get("resolved_config") or {}
    table = manifest.get("table") or cfg.get("table")
    return cfg.get("description"), (str(table) if table else None)


def _provenance(manifest: dict) -> str:
    rev = manifest.get("git_revision")
    dirty = manifest.get("git_dirty")
    git = "unknown" if not rev else str(rev)[:12] + (" (dirty)" if dirty else "")
    return (
        f"npmdm {manifest.get('npmdm', 'unknown')}, git {git}, "
        f"started {manifest.get('started', 'unknown')}, "
        f"finished {manifest.get('finished', 'unknown')}"
    )


def _read_comparison(results_dir: Path) -> pd.DataFrame | None:
    path = results_dir / "comparison.csv"
    if not path.is_file():
        return None
    try:
        frame = pd.read_csv(path)
    except (pd.errors.EmptyDataError, ValueError):
        return None
    return frame if len(frame) else None


def _comparison_table(frame: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """compare.markdown's table plus the other swept keys that tell its rows apart."""
    header, rows = _parse_md_table(comparison_markdown(frame))
    extra = [c for c in frame.columns if c not in COMPARISON_COLUMNS]
    if extra and len(rows) == len(frame):
        header = [*header, *extra]
        rows = [
            [*row, *(_fmt_key(v) for v in values)]
            for row, values in zip(rows, frame[extra].itertuples(index=False), strict=True)
        ]
    return header, rows


def _headline(frame: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Per controller and metric: the ratio simulated / published (median, range, count)."""
    found = list(dict.fromkeys(frame["metric"]))
    metrics = [m for m, _ in _METRIC_TITLES if m in found] + [
        m for m in found if m not in {k for k, _ in _METRIC_TITLES}
    ]
    rows = []
    for controller, sub in frame.groupby("controller", sort=False):
        row = [str(controller)]
        for metric in metrics:
            r = pd.to_numeric(sub.loc[sub["metric"] == metric, "ratio"], errors="coerce")
            r = r[np.isfinite(r)]
            if r.empty:
                row.append("–")
            elif len(r) == 1:
                row.append(f"{r.iloc[0]:.3g}")
            else:
                row.append(f"{r.median():.3g} ({r.min():.3g}–{r.max():.3g}, n={len(r)})")
        rows.append(row)
    return ["controller", *(f"{m}: simulated / published" for m in metrics)], rows


def _experiment_page(
    results_dir: Path,
    runs: pd.DataFrame,
    manifest: dict,
    tables: dict[str, pd.DataFrame],
    trace_pngs: list[Path],
) -> tuple[str, list[tuple]]:
    name = str(manifest.get("experiment", results_dir.name))
    description, table = _config_info(manifest)
    controllers = [str(c) for c in manifest.get("controllers", [])]
    failed = runs[runs["status"] != "ok"]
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
    facts.append(f"Provenance: {_provenance(manifest)}")
    facts.append(
        f"Runs: {len(runs)}, failed: {len(failed)}; controllers: "
        + ", ".join(f"`{c}`" for c in controllers or runs["controller"].drop_duplicates())
    )
    sweep_keys = list(manifest.get("sweep_keys", []))
    facts.append(
        "Swept: " + ", ".join(f"`{k}`" for k in sweep_keys) if sweep_keys else "Swept: nothing"
    )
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
        blocks.append(("table", *_frame_table(tables[metric])))
    comparison = _read_comparison(results_dir)
    if comparison is not None:
        blocks.append(("h", 2, "Simulated against published"))
        blocks.append(("p", "Ratio simulated / published per controller (`comparison.csv`):"))
        blocks.append(("table", *_headline(comparison)))
        blocks.append(("table", *_comparison_table(comparison)))
    blocks.append(("h", 2, "Error metrics"))
    blocks.append(("img", results_dir / "plots" / "errors.png", f"{name}: max error and RMSE"))
    blocks.append(("h", 2, "Time traces"))
    if not trace_pngs:
        blocks.append(("p", "No traces saved (rerun with `npmdm run --save-traces`)."))
    else:
        labels = {sc.slug: sc.label for sc in trace_figures.trace_scenarios(results_dir)}
        by_slug: dict[str, list[Path]] = {}
        for png in trace_pngs:
            by_slug.setdefault(png.parent.name, []).append(png)
        for i, (slug, pngs) in enumerate(by_slug.items()):
            blocks.append(("open", f"Scenario: {labels.get(slug, slug)}", i == 0))
            for png in pngs:
                caption = _FIGURE_CAPTIONS.get(png.name, png.stem)
                blocks.append(("img", png, f"{labels.get(slug, slug)}: {caption}"))
            blocks.append(("close",))
    return f"npmdm report: {name}", blocks


def _index_page(results_root: Path, dirs: list[Path]) -> tuple[str, list[tuple]]:
    summary_rows, sections = [], []
    for d in dirs:
        manifest = json.loads((d / "manifest.json").read_text())
        runs = pd.read_csv(d / "runs.csv", dtype={"status": str})
        name = str(manifest.get("experiment", d.name))
        description, table = _config_info(manifest)
        n_failed = int((runs["status"] != "ok").sum())
        summary_rows.append([name, description or "", table or "–", str(len(runs)), str(n_failed)])
        sec: list[tuple] = [("h", 2, name)]
        if description:
            sec.append(("p", description))
        sec.append(
            (
                "links",
                [(f"full report of {name}", f"{d.name}/report.md", f"{d.name}/report.html")],
            )
        )
        facts = [f"Runs: {len(runs)}, failed: {n_failed}", f"Provenance: {_provenance(manifest)}"]
        if table:
            facts.insert(0, f"Reproduces thesis Table {table}")
        sec.append(("ul", facts))
        comparison = _read_comparison(d)
        if comparison is not None:
            sec.append(("p", "Headline: ratio simulated / published (`comparison.csv`)"))
            sec.append(("table", *_headline(comparison)))
        errors = d / "plots" / "errors.png"
        if errors.is_file():
            sec.append(("img", errors, f"{name}: max error and RMSE"))
        scenarios = trace_figures.trace_scenarios(d)
        if scenarios:
            first = d / "plots" / "traces" / scenarios[0].slug / "error.png"
            if first.is_file():
                sec.append(("img", first, f"{name}, {scenarios[0].label}: tracking error e(t)"))
        sections.extend(sec)
    blocks: list[tuple] = [
        ("h", 1, "npmdm results"),
        ("p", f"{len(dirs)} experiments under `{results_root}`."),
        ("table", ["experiment", "description", "thesis table", "runs", "failed"], summary_rows),
        *sections,
    ]
    return "npmdm results", blocks
