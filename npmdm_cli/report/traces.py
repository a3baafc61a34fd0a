"""Time-trace figures of an experiment's runs (``npmdm run --save-traces``).

For every scenario (one combination of the swept values) whose runs kept traces,
:func:`trace_plots` writes into ``<results_dir>/plots/traces/<scenario_slug>/``:

``error.png``
    e(t) in nm, one line per controller; below it the same over the metric window (or,
    when that starts at 0, without the first 10 % of the run: the start transient), and
    the moving RMS of e on a log axis, cf. the thesis's Figures 10, 16, 29, 33-35, 49-52.
``weights.png``
    |W_i(t)| on a log axis, one panel per adaptive controller, one line per weight named
    by its feature (Figures 11-13, 17-19, 30-32).
``control.png``
    u, u_n, u_ad and u_dob, controllers overlaid (Figures 21, 40-41, 56).
``adaptive_terms.png``
    the adaptive terms W_i phi_i (Eq. 186), one panel per adaptive controller, one row
    per feature, each row scaled to its own max |W_i phi_i| (Figures 67-77).
``uncertainty.png``
    the ideal matched uncertainty (Eq. 45, 75-77) against the estimate u_ad, one panel per
    adaptive controller (Figures 14, 20, 26).

The metric window (``metrics.window_s``) is shaded on every time plot. A scenario's figures
are redrawn only when its inputs change (its runs' records and trace files, the window, the
plotting code): the hash of the inputs is kept in ``plots/.hash/traces/<scenario_slug>.hash``.
With ``jobs > 1`` each figure of a scenario is a job of its own (:func:`render_figure`),
scheduled longest first (:data:`FIGURE_COST`), so one scenario keeps both cores busy.

The figures about weights are written only if some controller of the scenario has
features. Long traces are drawn through a min/max envelope (a few thousand points per
line), so peaks and noise bands stay visible. At most :data:`MAX_SCENARIOS` scenarios are
drawn, evenly spread over the sorted swept values (first and last included).

This module finds the scenarios, loads their traces and schedules the drawing; each figure
is a module of :mod:`npmdm_cli.report.figures`.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.analysis.labels import key_label
from npmdm_cli.report.figures import source_hash
from npmdm_cli.report.figures.common import Trace, scenario_events
from npmdm_cli.report.figures.control import control_figure
from npmdm_cli.report.figures.error import error_figure
from npmdm_cli.report.figures.terms import terms_figure
from npmdm_cli.report.figures.uncertainty import uncertainty_figure
from npmdm_cli.report.figures.weights import weights_figure
from npmdm_cli.report.plots import Task, run_tasks
from npmdm_cli.report.tables import window_span
from npmdm_cli.util.npz import NpzError, load_npz

__all__ = [
    "FIGURE_COST",
    "MAX_SCENARIOS",
    "TRACE_FIGURES",
    "Scenario",
    "render_figure",
    "render_scenario",
    "trace_plots",
    "trace_pngs",
    "trace_scenarios",
    "trace_tasks",
]

MAX_SCENARIOS = 12
"""Most scenarios drawn per experiment."""

TRACE_FIGURES: tuple[str, ...] = (
    "error.png",
    "weights.png",
    "control.png",
    "adaptive_terms.png",
    "uncertainty.png",
)
"""File names per scenario, in the order they are written."""

_NEEDED = ("t", "e", "u", "u_n", "u_ad", "u_dob", "W", "u_ad_terms", "delta_ideal", "features")


@dataclass
class Scenario:
    """One combination of swept values and the runs of it that kept traces."""

    slug: str
    label: str
    values: dict[str, object]
    runs: pd.DataFrame = field(repr=False)


def _fmt_value(v: object) -> str:
    if isinstance(v, bool | np.bool_):
        return str(v)
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        return "nan" if math.isnan(v) else f"{float(v):.6g}"
    return str(v)


def _slug_part(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", text).strip("_") or "x"


def _scenario_slugs(keys: list[str], combos: list[tuple]) -> list[str]:
    if not keys:
        return ["all"] * len(combos)
    short = [k.rsplit(".", 1)[-1] for k in keys]
    names = short if len(set(short)) == len(short) else keys
    slugs, seen = [], set()
    for i, combo in enumerate(combos):
        slug = "__".join(
            f"{_slug_part(n)}-{_slug_part(_fmt_value(v))}"
            for n, v in zip(names, combo, strict=True)
        )
        if slug in seen:  # values equal after formatting: keep directories distinct
            slug = f"{slug}__{i}"
        seen.add(slug)
        slugs.append(slug)
    return slugs


def _read(results_dir: Path) -> tuple[pd.DataFrame, dict]:
    manifest_path, runs_path = results_dir / "manifest.json", results_dir / "runs.csv"
    if not manifest_path.is_file() or not runs_path.is_file():
        return pd.DataFrame(), {}
    manifest = json.loads(manifest_path.read_text())
    runs = pd.read_csv(runs_path, dtype={"run_key": str, "controller": str, "status": str})
    return runs, manifest


def trace_scenarios(results_dir: Path) -> list[Scenario]:
    """The scenarios of ``results_dir`` that have traces, sorted by swept values, capped.

    Parameters
    ----------
    results_dir : pathlib.Path
        An ``npmdm run`` output directory.

    Returns
    -------
    list[Scenario]
        At most :data:`MAX_SCENARIOS`, evenly spread over the sorted scenarios; empty if
        there is no ``traces/`` directory or no run has a trace file.
    """
    results_dir = Path(results_dir)
    trace_dir = results_dir / "traces"
    if not trace_dir.is_dir():
        return []
    runs, manifest = _read(results_dir)
    if runs.empty or "run_key" not in runs:
        return []
    runs = runs[[(trace_dir / f"{k}.npz").is_file() for k in runs["run_key"]]]
    if runs.empty:
        return []
    keys = [k for k in manifest.get("sweep_keys", []) if k in runs.columns]
    if keys:
        groups = list(runs.groupby(keys, sort=True, dropna=False))
        combos = [g if isinstance(g, tuple) else (g,) for g, _ in groups]
        frames = [f for _, f in groups]
    else:
        combos, frames = [()], [runs]
    slugs = _scenario_slugs(keys, combos)
    scenarios = [
        Scenario(
            slug=slug,
            label=", ".join(
                f"{key_label(k)} = {_fmt_value(v)}" for k, v in zip(keys, combo, strict=True)
            )
            or "all runs",
            values=dict(zip(keys, combo, strict=True)),
            runs=frame,
        )
        for slug, combo, frame in zip(slugs, combos, frames, strict=True)
    ]
    if len(scenarios) > MAX_SCENARIOS:
        pick = np.unique(np.round(np.linspace(0, len(scenarios) - 1, MAX_SCENARIOS)).astype(int))
        scenarios = [scenarios[i] for i in pick]
    return scenarios


def _load_traces(results_dir: Path, scenario: Scenario, controllers: list[str]) -> list[Trace]:
    runs = scenario.runs
    order = {c: i for i, c in enumerate(controllers)}
    extra = [c for c in runs["controller"].drop_duplicates() if c not in order]
    for c in extra:
        order[c] = len(order)
    traces = []
    for _, row in sorted(runs.iterrows(), key=lambda r: order[r[1]["controller"]]):
        try:
            data = load_npz(results_dir / "traces" / f"{row['run_key']}.npz", set(_NEEDED))
        except NpzError as exc:  # a damaged trace costs its figure, not the report
            print(f"npmdm: warning: {exc}; its trace figures are left out", file=sys.stderr)
            continue
        if "t" not in data or "e" not in data:
            continue
        n = len(data["t"])
        data.setdefault("features", np.array([], dtype=str))
        nf = len(data["features"])
        for k in ("W", "u_ad_terms"):
            data.setdefault(k, np.zeros((n, nf)))
        for k in ("u", "u_n", "u_ad", "u_dob", "delta_ideal"):
            data.setdefault(k, np.full(n, np.nan))
        traces.append(
            Trace(
                controller=str(row["controller"]),
                color=f"C{order[row['controller']] % 10}",
                status=str(row.get("status", "ok")),
                rmse_nm=float(row.get("rmse_nm", np.nan)),
                max_error_nm=float(row.get("max_error_nm", np.nan)),
                data=data,
            )
        )
    return traces


def _title(experiment: str, scenario: Scenario, what: str, window=None) -> str:
    """The figure's title: experiment, what it shows, the scenario and the metric window."""
    span = f"; metric window {window_span(window)}" if window else ""
    return f"{experiment}: {what}\n{scenario.label}{span}"


def _context(results_dir: Path) -> dict:
    _, manifest = _read(results_dir)
    cfg = manifest.get("resolved_config") or {}
    position = cfg.get("metrics", {}).get("position", "measured")
    window = cfg.get("metrics", {}).get("window_s")
    return {
        "experiment": str(manifest.get("experiment", results_dir.name)),
        "controllers": [str(c) for c in manifest.get("controllers", [])],
        "ylabel": "e = r \u2212 y (nm)" if position == "measured" else "e = r \u2212 x\u2081 (nm)",
        "window": tuple(window) if window else None,
        "events": scenario_events(cfg),
    }


FIGURE_COST: dict[str, float] = {
    "error.png": 1.0,
    "weights.png": 0.95,
    "control.png": 0.8,
    "adaptive_terms.png": 0.85,
    "uncertainty.png": 0.7,
}
"""Relative drawing time of each figure (CPU seconds for three controllers, measured on
the catalogue); orders the parallel jobs, longest first."""

_LOADED: dict[tuple, list[Trace]] = {}


def _traces(results_dir: Path, sc: Scenario, controllers: list[str]) -> list[Trace]:
    """The scenario's traces, kept for the next figure drawn by this process (one scenario)."""
    files = [results_dir / "traces" / f"{k}.npz" for k in sc.runs["run_key"]]
    stats = tuple((f.name, f.stat().st_mtime_ns) for f in files if f.is_file())
    key = (str(results_dir), sc.slug, stats, tuple(controllers))
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = _load_traces(results_dir, sc, controllers)
    return _LOADED[key]


def render_figure(results_dir: Path, sc: Scenario, ctx: dict, name: str) -> Path | None:
    """Draw the figure ``name`` (one of :data:`TRACE_FIGURES`) of one scenario.

    The old file is removed first; a figure about weights is not written when no run of
    the scenario has features, and none is written without traces. Returns its path or None.
    """
    path = results_dir / "plots" / "traces" / sc.slug / name
    path.unlink(missing_ok=True)
    traces = _traces(results_dir, sc, ctx["controllers"])
    if not traces:
        return None
    exp, window, events = ctx["experiment"], ctx["window"], ctx["events"]
    if name == "error.png":
        title = _title(exp, sc, "tracking error", window)
        return error_figure(traces, title, ctx["ylabel"], path, window, events)
    if name == "control.png":
        return control_figure(
            traces, _title(exp, sc, "control signals", window), path, window, events
        )
    adaptive = [tr for tr in traces if tr.adaptive]
    if not adaptive:
        return None
    if name == "weights.png":
        return weights_figure(adaptive, _title(exp, sc, "adaptive weights", window), path, window)
    if name == "adaptive_terms.png":
        title = _title(exp, sc, "adaptive terms W_i \u03c6_i (Eq. 186)", window)
        return terms_figure(adaptive, title, path)
    if name == "uncertainty.png":
        title = _title(exp, sc, "ideal vs estimated matched uncertainty", window)
        return uncertainty_figure(adaptive, title, path, window)
    raise ValueError(f"unknown trace figure {name!r}")


def render_scenario(results_dir: Path, sc: Scenario, ctx: dict) -> list[Path]:
    """Draw the figures of one scenario into ``plots/traces/<slug>/``; then remove the
    figures there that were not drawn (not the folder first: another command drawing the
    same folder at the same time would lose the folder under its file)."""
    out = results_dir / "plots" / "traces" / sc.slug
    drawn = [render_figure(results_dir, sc, ctx, name) for name in TRACE_FIGURES]
    _LOADED.clear()
    kept = [p for p in drawn if p is not None]
    if out.is_dir():
        for stale in set(out.iterdir()) - {Path(p) for p in kept}:
            if stale.is_file() and stale.suffix == ".png":
                stale.unlink(missing_ok=True)
    return kept


def trace_tasks(results_dir: Path) -> list[Task]:
    """One rendering task per scenario, keyed on its runs, their trace files and the window.

    Scenario folders under ``plots/traces/`` that are no longer drawn are removed.
    """
    results_dir = Path(results_dir)
    scenarios = trace_scenarios(results_dir)
    out_root = results_dir / "plots" / "traces"
    slugs = {sc.slug for sc in scenarios}
    if out_root.is_dir():
        for d in out_root.iterdir():
            if d.name not in slugs:
                shutil.rmtree(d) if d.is_dir() else d.unlink()
    if not scenarios:
        if out_root.is_dir():
            shutil.rmtree(out_root)
        return []
    ctx = _context(results_dir)
    tasks = []
    for sc in scenarios:
        files = []
        for r in sc.runs.itertuples(index=False):
            st = (results_dir / "traces" / f"{r.run_key}.npz").stat()
            files.append([r.run_key, r.status, st.st_size, st.st_mtime_ns])
        out = out_root / sc.slug
        tasks.append(
            Task(
                outputs=[out / "error.png", out / "control.png"],
                key={"ctx": ctx, "label": sc.label, "files": files, "figures": source_hash()},
                fn=render_scenario,
                args=(results_dir, sc, ctx),
                sidecar=results_dir / "plots" / ".hash" / "traces" / f"{sc.slug}.hash",
                # with jobs > 1 each figure is its own job (most experiments have one
                # scenario); the cost scales with the runs (lines) drawn
                parts=[
                    (render_figure, (results_dir, sc, ctx, name), FIGURE_COST[name] * len(sc.runs))
                    for name in TRACE_FIGURES
                ],
            )
        )
    return tasks


def trace_pngs(results_dir: Path) -> list[Path]:
    """The trace figures on disk, scenario by scenario in the order of :data:`TRACE_FIGURES`."""
    out = []
    for sc in trace_scenarios(results_dir):
        d = Path(results_dir) / "plots" / "traces" / sc.slug
        out += [d / name for name in TRACE_FIGURES if (d / name).is_file()]
    return out


def trace_plots(results_dir: Path, jobs: int = 1) -> list[Path]:
    """Write the trace figures of every scenario of an experiment (see the module docstring).

    Figures of scenarios no longer present do not linger; a scenario whose inputs are
    unchanged since the last call is not redrawn.

    Parameters
    ----------
    results_dir : pathlib.Path
        An ``npmdm run`` output directory; runs without a ``traces/<run_key>.npz`` are left
        out.
    jobs : int, optional
        Worker processes drawing scenarios in parallel.

    Returns
    -------
    list[pathlib.Path]
        The PNGs (drawn now or kept), scenario by scenario in the order of
        :data:`TRACE_FIGURES`; empty when there are no traces.
    """
    run_tasks(trace_tasks(results_dir), jobs=jobs)
    return trace_pngs(results_dir)
