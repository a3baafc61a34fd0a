"""Report pages of experiments and of a results folder: what was reproduced, then each run.

``npmdm run`` writes one directory per experiment (``runs.csv``, ``manifest.json``, see
:mod:`npmdm_cli.report.tables`). :func:`report_experiment` adds::

        tables/<metric>.csv   for max_error_nm, rmse_nm, p95_abs_error_nm, p99_abs_error_nm
        tables/failed.csv     run_key, controller, reason of the runs not "ok" (only if any)
        tables/tableNN_*.csv  the thesis-layout tables, if the config names thesis tables
        comparison.csv        simulated against published, likewise
        plots/errors.png      max error and RMSE against the first swept key
        plots/published.png   simulated against published (npmdm_cli.report.plots)
        plots/traces/<scenario>/*.png   time traces, if the run kept traces/ (report.traces)
        report.md             everything above on one page, images linked relatively
        report.html           the same page self-contained: images as base64 data URIs

A figure is redrawn only when its inputs changed (:func:`npmdm_cli.report.plots.run_tasks`)
and figures are drawn in parallel with ``jobs > 1``. An experiment whose inputs (runs.csv,
manifest, published data, rendering code) are unchanged since its last report is not
rendered again at all: its pages are rewritten from the blocks kept in its content-hash
stamp (:mod:`npmdm_cli.report.stamp`), byte for byte what a full render writes.

:func:`report_all` reports every experiment under a folder (at any depth, so results
written with ``npmdm run --out`` are found) and writes ``report.md`` / ``report.html`` in
it; :func:`report_catalogue` writes the page of ``npmdm reproduce``. Both pages open with
the reproduction table (published, simulated, ratio, per thesis table) and the thesis's
claims with their verdicts, then one section per experiment: its thesis-layout tables
(caption: the metric window), plots and provenance.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from npmdm_cli.published.compare import row_keys, write_comparison
from npmdm_cli.published.evaluation import evaluate
from npmdm_cli.report import stamp
from npmdm_cli.report.claims import inputs_digest, left_out
from npmdm_cli.report.experiment_page import experiment_page, provenance
from npmdm_cli.report.index_page import index_blocks, index_page, provenances
from npmdm_cli.report.render import write_pages
from npmdm_cli.report.tables import (
    load_results,
    manifest_window,
    window_span,
    write_tables,
    write_tables_readme,
)

__all__ = [
    "experiment_dirs",
    "report_all",
    "report_catalogue",
    "report_experiment",
    "report_stages",
]

INDEX_STAMP = ".index-stamp.json"
"""The stamp of a results folder's index page (``npmdm report``, ``npmdm reproduce``)."""


def _fresh(results_dir: Path) -> tuple[str, dict, tuple | None]:
    """The input digest, the manifest and, if the stamp matches, ``(written, page)``."""
    manifest_path = results_dir / "manifest.json"
    if not manifest_path.is_file() or not (results_dir / "runs.csv").is_file():
        return "", {}, None  # the full path raises the FileNotFoundError
    manifest = json.loads(manifest_path.read_text())
    digest = stamp.input_digest(results_dir, manifest)
    return digest, manifest, stamp.fresh_page(results_dir, digest, provenance(manifest))


def _prepare(results_dir: Path) -> tuple[list, dict]:
    """Tables and comparison of one experiment, and the figure tasks it needs.

    With an up-to-date stamp nothing is computed: no tasks, and the state holds the page.
    """
    digest, _, cached = _fresh(results_dir)
    if cached is not None:
        return [], dict(dir=results_dir, cached=cached)
    stamp.clear(results_dir)
    # late: plots imports pandas, which a report reused from its stamp never needs
    from npmdm_cli.report import plots as P

    runs, manifest = load_results(results_dir)
    sweep_keys = list(manifest.get("sweep_keys", []))
    name = str(manifest.get("experiment", results_dir.name))
    tables, written = write_tables(results_dir, runs, manifest)
    plots_dir = results_dir / "plots"
    plots_dir.mkdir(exist_ok=True)
    errors = plots_dir / "errors.png"
    span = f"metric window {window_span(manifest_window(manifest))}"
    title = f"{name}: max error and RMSE; {span}"
    key = {"tables": {m: t.to_csv() for m, t in tables.items()}, "sweep": sweep_keys, "t": title}
    tasks = [P.Task([errors], key, P.errors_plot, (tables, sweep_keys, title, errors))]
    written.append(errors)
    comparison = None
    if "preset" in runs.columns:
        comparison, more = write_comparison(results_dir, runs, manifest)
        written.extend(more)
    written.insert(written.index(errors), write_tables_readme(results_dir, manifest, written))
    published = plots_dir / "published.png"
    if comparison is not None and len(comparison) and comparison["simulated"].notna().any():
        rk = row_keys()
        key = {"frame": comparison.to_csv(), "keys": rk, "t": f"{name} ({span})"}
        args = (comparison, rk, published, f"{name} ({span})")
        tasks.append(P.Task([published], key, P.comparison_plot, args))
        written.append(published)
    else:
        published.unlink(missing_ok=True)
    has_traces = (results_dir / "traces").is_dir()
    if has_traces:
        from npmdm_cli.report.traces import trace_tasks  # late: pandas and matplotlib

        tasks += trace_tasks(results_dir)
    elif (plots_dir / "traces").is_dir():
        shutil.rmtree(plots_dir / "traces")
    state = dict(dir=results_dir, runs=runs, manifest=manifest, tables=tables, written=written)
    state["digest"] = digest
    return tasks, state


def _finish(state: dict) -> list[Path]:
    """Write the pages of a prepared experiment (and its stamp); returns its artefacts."""
    d = state["dir"]
    if "cached" in state:
        written, page = state["cached"]
        write_pages(d, page)
        return written
    pngs, scenarios = [], []
    if (d / "traces").is_dir():
        from npmdm_cli.report.traces import trace_pngs, trace_scenarios  # late: pandas, matplotlib

        pngs = trace_pngs(d)
        scenarios = [(sc.slug, sc.label) for sc in trace_scenarios(d)]
    manifest = state["manifest"]
    title, blocks = experiment_page(d, state["runs"], manifest, state["tables"], pngs)
    frozen, blocks = stamp.roundtrip(blocks, d, provenance(manifest))
    write_pages(d, (title, blocks))
    written = [*state["written"], *pngs]
    stamp.write_stamp(d, state["digest"], written, (title, frozen), scenarios)
    return written


def _run_tasks(tasks: list, jobs: int) -> None:
    if tasks:
        from npmdm_cli.report.plots import run_tasks  # late: pandas

        run_tasks(tasks, jobs=jobs)


def report_experiment(results_dir: Path, jobs: int = 1) -> list[Path]:
    """Write the tables, figures and pages of one experiment.

    Parameters
    ----------
    results_dir : pathlib.Path
        Directory written by ``npmdm run``, holding ``runs.csv`` and ``manifest.json``.
    jobs : int, optional
        Worker processes drawing the figures.

    Returns
    -------
    list[pathlib.Path]
        The data artefacts (written now or kept because their inputs are unchanged):
        ``tables/<metric>.csv`` for each of :data:`TABLE_METRICS`, ``tables/failed.csv`` if
        any run is not "ok" (a stale one is removed otherwise), ``plots/errors.png``, then
        ``comparison.csv``, the thesis-layout tables and ``plots/published.png`` if the
        experiment names thesis tables, and the trace figures. The pages
        :data:`~npmdm_cli.report.render.REPORT_PAGES` are always written too, but not listed.

    Raises
    ------
    FileNotFoundError
        If ``runs.csv`` or ``manifest.json`` is missing.
    ValueError
        If ``runs.csv`` lacks a required, swept or table-metric column, or two runs share
        the same swept values and controller.
    """
    tasks, state = _prepare(Path(results_dir))
    _run_tasks(tasks, jobs)
    return _finish(state)


def report_stages(results_dir: Path) -> tuple[list, Callable[[], list[Path]]]:
    """:func:`report_experiment` for a caller that draws the figures itself.

    Writes the tables and the comparison now; returns the figure tasks
    (:class:`npmdm_cli.report.plots.Task`) and ``finish()``, which writes the pages and
    returns the artefacts once those tasks are rendered.
    """
    tasks, state = _prepare(Path(results_dir))
    return tasks, lambda: _finish(state)


def experiment_dirs(results_root: Path) -> list[Path]:
    """Folders under ``results_root`` (at any depth) holding a ``runs.csv``, in path order.

    The folders of an experiment itself (``runs/``, ``traces/``, ``plots/``) are not searched.
    """
    results_root = Path(results_root)
    if not results_root.is_dir():
        return []
    found = []
    for path in sorted(results_root.rglob("runs.csv")):
        d = path.parent
        if d == results_root:
            continue
        if any((parent / "runs.csv").is_file() for parent in d.parents if parent != d):
            continue  # inside another experiment
        found.append(d)
    return found


def _index_inputs(d: Path) -> dict | None:
    """What the index page shows of experiment ``d`` besides its provenance line, as
    digests; None if that cannot be told without rendering (trace scenarios not stamped)."""
    manifest = json.loads((d / "manifest.json").read_text())
    scenarios: list | None = []
    first_trace = None
    if (d / "traces").is_dir():
        scenarios = stamp.scenarios(d, manifest)
        if scenarios is None:
            return None
        if scenarios:
            first_trace = (d / "plots" / "traces" / scenarios[0][0] / "error.png").is_file()
    tables = sorted((d / "tables").glob("table[0-9][0-9]_*.csv"))
    return {
        "inputs": stamp.input_digest(d, manifest),
        "comparison": stamp.file_sha(d / "comparison.csv"),
        "tables": [[p.name, stamp.file_sha(p)] for p in tables],
        "plots": [(d / "plots" / png).is_file() for png in ("published.png", "errors.png")],
        "scenarios": scenarios,
        "first_trace": first_trace,
    }


def _index_digest(
    results_root: Path,
    dirs: list[Path],
    title: str,
    claims: str | None,
    catalogue: Path | None = None,
) -> str | None:
    """SHA-256 of the index page's inputs (each experiment's :func:`_index_inputs`, the
    claims' digest, what is not judged, title, folder and code), None if one cannot be told."""
    if claims is None:
        return None
    parts: dict[str, Any] = {
        "root": str(results_root),
        "title": title,
        "claims": claims,
        "left_out": left_out(results_root, dirs, catalogue),
        "code": stamp.code_digest(*stamp.CODE_PARTS, "published"),
        "dirs": [],
    }
    for d in dirs:
        inputs = _index_inputs(d)
        if inputs is None:
            return None
        parts["dirs"].append([d.relative_to(results_root).as_posix(), inputs])
    return stamp.digest_of(parts)


def _write_index(
    results_root: Path,
    dirs: list[Path],
    title: str,
    claims_digest: str | None,
    claims,
    catalogue: Path | None = None,
) -> None:
    """Write the index page; reuse its stamped blocks while :func:`_index_digest` matches.

    ``claims()`` gives the claims frame, called only when the page is rendered;
    ``catalogue`` as :func:`npmdm_cli.report.index_page.index_blocks`.
    """
    digest = _index_digest(results_root, dirs, title, claims_digest, catalogue)
    cached = stamp.load(results_root / INDEX_STAMP, digest)
    if cached is None:
        title, blocks = index_blocks(results_root, dirs, claims(), title, None, catalogue)
        cached = [title, stamp.freeze(blocks, results_root)]
        stamp.save(results_root / INDEX_STAMP, digest, [], cached)
    title, frozen = cached
    write_pages(results_root, (title, stamp.thaw(frozen, results_root, provenances(dirs))))


def report_all(results_root: Path, jobs: int = 1, catalogue: Path | None = None) -> list[Path]:
    """Report every experiment under ``results_root`` and write its index page.

    Parameters
    ----------
    results_root : pathlib.Path
        A folder of experiment outputs (``results/``): every folder below it with a
        ``runs.csv`` is reported, in path order (see :func:`experiment_dirs`).
    jobs : int, optional
        Worker processes drawing the figures of all experiments.
    catalogue : pathlib.Path, optional
        The catalogue's configs: only an experiment run as the catalogue gives it enters
        the verdict and the claims (:func:`npmdm_cli.published.judged.not_judged`; without
        it, any run with ``--set`` overrides or a machine model is left out).

    Returns
    -------
    list[pathlib.Path]
        All files of :func:`report_experiment`, experiment by experiment. ``report.md``
        and ``report.html`` are also written in ``results_root``: the reproduction table
        and the claims, then every experiment with its comparison and error plots.

    Raises
    ------
    FileNotFoundError
        If no folder below ``results_root`` contains a ``runs.csv``.
    """
    results_root = Path(results_root)
    dirs = experiment_dirs(results_root)
    if not dirs:
        raise FileNotFoundError(
            f"no experiment results under {results_root}: no subdirectory contains a "
            "runs.csv (run `npmdm run` first)"
        )
    prepared = [_prepare(d) for d in dirs]
    _run_tasks([t for tasks, _ in prepared for t in tasks], jobs)
    written = [p for _, state in prepared for p in _finish(state)]
    digest = inputs_digest(results_root)
    _write_index(
        results_root,
        dirs,
        "npmdm results",
        digest,
        lambda: evaluate(results_root, left_out(results_root, dirs, catalogue)),
        catalogue,
    )
    return written


def report_catalogue(results_root: Path, names: list[str], model: str | None = None) -> Path:
    """The page of ``npmdm reproduce``: only the catalogue experiments ``names``.

    Reads ``claims.csv`` of ``results_root``; with ``model`` (``reproduce --model``) a
    section after the claims puts nominal and calibrated side by side
    (:func:`npmdm_cli.report.model_pages.model_blocks`). Returns the path of ``report.html``.
    """
    results_root = Path(results_root)
    claims_csv = results_root / "claims.csv"
    dirs = [results_root / n for n in names if (results_root / n / "runs.csv").is_file()]
    title = "npmdm reproduce: the thesis's tables and claims"

    def claims():
        import pandas as pd  # late: only when the page is rendered

        return pd.read_csv(claims_csv)

    if model is None:
        _write_index(results_root, dirs, title, stamp.file_sha(claims_csv), claims)
        return results_root / "report.html"
    import pandas as pd  # late: only when the page is rendered

    from npmdm_cli.report.model_pages import model_blocks  # late: pandas and matplotlib

    model_csv = results_root / "models" / model / "reproduction.csv"
    model_frame = None
    if model_csv.is_file() and model_csv.stat().st_size:
        model_frame = (model, pd.read_csv(model_csv, dtype={"row": str}))
    title, blocks = index_page(results_root, dirs, claims(), title, model_frame)
    at = next(i for i, b in enumerate(blocks) if b[:3] == ("h", 2, "Experiments"))
    blocks[at:at] = model_blocks(results_root, model, row_keys())
    stamp.save(results_root / INDEX_STAMP, None, [], None)  # the nominal page is not this one
    write_pages(results_root, (title, blocks))
    return results_root / "report.html"
