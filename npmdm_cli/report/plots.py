"""Error and published-vs-simulated figures, drawn to be read at a glance, and their cache.

``plots/errors.png``
    Max error and RMSE against the first swept key (its name and unit on the x axis, e.g.
    "amplitude (µm)"), one line per controller; bars per controller when nothing is swept.
``plots/published.png``
    Simulated values (filled markers, solid) beside the thesis's (hollow, dashed).

Conventions: legends outside the data; a controller whose values equal another's
(``mrac_un`` and ``new_mrac`` in the simulation, say) is drawn dashed with hollow markers and
labelled "= new_mrac", so no curve hides another unannounced; log axes carry plain decade
ticks (0.1, 1, 10, ...) and no "9×10⁰" minor labels.

Both are laid out by :func:`npmdm_cli.report.figures.common.fixed_layout` (margins measured
from the texts, no layout engine: a constrained layout measures every axes through its
ticks) and written as the trace figures are (:func:`npmdm_cli.report.figures.common.save`).

Every figure is rendered through :func:`render`: a figure whose inputs (data, title, and the
source of this module, :mod:`npmdm_cli.report.axes`, :mod:`npmdm_cli.report.traces` and
:mod:`npmdm_cli.report.figures.common`) hash to the value in its
sidecar ``plots/.hash/<name>.png.hash`` is kept; :func:`run_tasks` renders the others, in parallel
worker processes with ``jobs > 1``.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.analysis.metrics import METRIC_LABELS
from npmdm_cli.report.axes import LOG_SPAN, _scaled, axis_quantity, decade_ticks, log_axis
from npmdm_cli.util.workers import kill_pool, signals_held, worker_init

__all__ = ["Task", "comparison_plot", "errors_plot", "identical_to", "render", "run_tasks"]

_PLOT_METRICS = tuple(METRIC_LABELS.items())
_MARKERS = "osd^v<>p*h"


def _code_hash() -> str:
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in ("plots.py", "axes.py", "traces.py", "figures/common.py"):
        h.update((here / name).read_bytes())
    return h.hexdigest()


def _mpl():
    import matplotlib  # late: only when a figure is drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


COINCIDE_RTOL = 1e-3
"""Curves within this relative difference everywhere are drawn as coinciding."""


def identical_to(table: pd.DataFrame, rtol: float = COINCIDE_RTOL) -> dict[str, str]:
    """Controller -> the earlier controller whose column has the same values (within ``rtol``)."""
    out: dict[str, str] = {}
    cols = list(table.columns)
    for j, c in enumerate(cols):
        a = table[c].to_numpy(dtype=float)
        for prev in cols[:j]:
            if prev in out:
                continue
            b = table[prev].to_numpy(dtype=float)
            if np.isfinite(a).any() and np.allclose(a, b, rtol=rtol, atol=0.0, equal_nan=True):
                out[str(c)] = str(prev)
                break
    return out


def coincide_label(name: str, table: pd.DataFrame, same: dict[str, str]) -> str:
    """``"mrac_un (= new_mrac)"``, or ``"(≈ new_mrac, < 0.1 %)"`` when not bit-equal."""
    if name not in same:
        return name
    a, b = table[name].to_numpy(dtype=float), table[same[name]].to_numpy(dtype=float)
    exact = np.allclose(a, b, rtol=1e-12, atol=0.0, equal_nan=True)
    return f"{name} (= {same[name]})" if exact else f"{name} (\u2248 {same[name]}, < 0.1 %)"


# errors.png
def errors_plot(
    tables: dict[str, pd.DataFrame], sweep_keys: list[str], title: str, path: Path
) -> Path:
    """Max error and RMSE against the first swept key (or bars per controller)."""
    from npmdm_cli.report.figures.common import fixed_layout, save  # late: matplotlib

    plt = _mpl()
    ncols = 2 if sweep_keys else 1
    fig, axes = plt.subplots(1, ncols, figsize=(5.0 * ncols + 2.4, 4.2), squeeze=False)
    try:
        if sweep_keys:
            legend = _sweep_axes(axes[0], tables, sweep_keys)
        else:
            legend = _bar_axes(axes[0, 0], tables)
        fig.suptitle(title)
        fixed_layout(fig, axes, legend)
    except BaseException:
        plt.close(fig)
        raise
    return save(fig, path)


def _style(i: int, j: int, same: str | None) -> dict[str, Any]:
    marker = _MARKERS[j % len(_MARKERS)]
    if same is None:
        return dict(color=f"C{i % 10}", marker=marker, ls="-", lw=1.4, ms=5)
    return dict(color=f"C{i % 10}", marker=marker, ls=(0, (4, 3)), lw=1.6, ms=9, mfc="none")


def _sweep_axes(axes, tables: dict[str, pd.DataFrame], sweep_keys: list[str]):
    first, rest = sweep_keys[0], sweep_keys[1:]
    index = tables["max_error_nm"].index.to_frame(index=False)
    # keys swept together with the first (a zip sweep) label no groups of their own
    rest = [
        k for k in rest if index.groupby(first, dropna=False)[k].nunique(dropna=False).max() > 1
    ]
    x_all = tables["max_error_nm"].index.get_level_values(first)
    xlabel, scale = axis_quantity(first, list(x_all))
    log_x = log_axis(x_all)
    same = identical_to(tables["max_error_nm"])
    same = {c: p for c, p in same.items() if identical_to(tables["rmse_nm"]).get(c) == p}
    names = {c: coincide_label(str(c), tables["rmse_nm"], same) for c in tables["rmse_nm"]}
    for ax, (metric, label) in zip(axes, _PLOT_METRICS, strict=True):
        table = tables[metric].reset_index()
        groups = table.groupby(rest, sort=False) if rest else [((), table)]
        for j, (combo, sub) in enumerate(groups):
            combo = combo if isinstance(combo, tuple) else (combo,)
            suffix = ", ".join(f"{k}={v}" for k, v in zip(rest, combo, strict=True))
            for i, c in enumerate(tables[metric].columns):
                name = names[c]
                x = _scaled(sub[first], scale)
                ax.plot(
                    x,
                    sub[c],
                    label=f"{name}, {suffix}" if suffix else name,
                    **_style(i, j, same.get(c)),
                )
        y = tables[metric].to_numpy(dtype=float)
        y = y[np.isfinite(y)]
        if log_x:
            ax.set_xscale("log")
            xs = _scaled(x_all, scale)
            decade_ticks(ax.xaxis, np.nanmin(xs), np.nanmax(xs))
        if y.size and np.all(y > 0) and (log_x or y.max() / y.min() > LOG_SPAN):
            ax.set_yscale("log")
            decade_ticks(ax.yaxis, y.min(), y.max())
        ax.set_xlabel(xlabel)
        ax.set_ylabel(label)
        ax.grid(True, which="major", alpha=0.35)
        ax.grid(True, which="minor", alpha=0.12)
    handles, labels = axes[0].get_legend_handles_labels()
    fig = axes[0].figure
    if len(labels) <= 10:
        return fig.legend(handles, labels, loc="outside right upper", fontsize="small")
    width, height = fig.get_size_inches()
    fig.set_size_inches(width, height + 0.2 * -(-len(labels) // 3))
    return fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize="small")


def _bar_axes(ax, tables: dict[str, pd.DataFrame]):
    controllers = [str(c) for c in tables["max_error_nm"].columns]
    x = np.arange(len(controllers))
    width = 0.8 / len(_PLOT_METRICS)
    for k, (metric, label) in enumerate(_PLOT_METRICS):
        values = tables[metric].iloc[0].to_numpy(dtype=float)
        ax.bar(x + (k - (len(_PLOT_METRICS) - 1) / 2) * width, values, width, label=label)
    ax.set_xticks(x, controllers, rotation=20, ha="right")
    ax.set_xlabel("controller")
    ax.set_ylabel("error (nm)")
    ax.grid(True, axis="y", alpha=0.3)
    return ax.figure.legend(loc="outside right upper", fontsize="small")


# published.png
def comparison_plot(frame: pd.DataFrame, row_keys: dict[int, str], path: Path, title: str) -> Path:
    """Published values beside the simulated ones, per metric, over the ratio of the two.

    Top row, one axes per metric (max error and RMSE never share one): rows that vary a key
    are drawn against its value (log axes as in the thesis's Figures 37-39, 43-47, 55), its
    name and unit on the x axis (``row_keys``: table -> key), simulated filled and solid,
    thesis hollow and dashed; rows that are controllers (Tables 2, 3, 13) as paired bars.
    Bottom row: every cell's ratio simulated / published on a log axis over the shaded
    band within x1.5 (:data:`npmdm_cli.published.verdicts.BARS`' bar for "reproduced"), with
    dotted lines at x2; the controllers' markers are offset a little along x so that no
    marker hides another, and the axes' title counts the cells inside the band.
    """
    from npmdm_cli.report.figures.common import fixed_layout, save  # late: matplotlib

    plt = _mpl()
    frame = frame[frame["simulated"].notna()]
    metrics = [m for m, _ in _PLOT_METRICS if m in set(frame["metric"])]
    fig, axes = plt.subplots(
        2,
        len(metrics),
        figsize=(5.2 * len(metrics) + 2.6, 6.6),
        squeeze=False,
        gridspec_kw={"height_ratios": [3.0, 1.5]},
    )
    try:
        for top, low, metric in zip(axes[0], axes[1], metrics, strict=True):
            sub = frame[frame["metric"] == metric]
            if sub["row_value"].notna().any():
                key = next((row_keys[t] for t in sub["table"].unique() if t in row_keys), "")
                lined = sub[sub["row_value"].notna()]
                _comparison_lines(top, lined, key)
                _ratio_strip(low, lined, key)
            else:
                _comparison_bars(top, sub)
                _ratio_strip(low, sub, None)
            top.set_ylabel(dict(_PLOT_METRICS)[metric])
            top.grid(True, which="major", alpha=0.35)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        band_h, band_l = axes[1, 0].get_legend_handles_labels()
        legend = fig.legend(
            handles + band_h, labels + band_l, loc="outside right upper", fontsize="small"
        )
        tables = ", ".join(str(t) for t in sorted(set(frame["table"])))
        lines = frame["row_value"].notna().any()
        how = ("(filled, solid)", "(hollow, dashed)") if lines else ("(blue)", "(grey)")
        fig.suptitle(f"{title}: simulated {how[0]} vs thesis Table {tables} {how[1]}")
        fixed_layout(fig, axes, legend)
    except BaseException:
        plt.close(fig)
        raise
    return save(fig, path)


RATIO_BAND = 1.5
"""The band drawn on every published-vs-simulated figure (the bar of "reproduced")."""


def _ratio_strip(ax, sub: pd.DataFrame, key: str | None, tag: str = "", faint: bool = False) -> str:
    """Ratio simulated / published per cell over the shaded band within x1.5.

    ``key`` is the rows' swept key (x: its value, as the axes above), or None when the rows
    are controllers (x: the controller, as the bars above). ``faint`` draws grey hollow
    markers and no band (a second series on the same strip, e.g. the nominal simulation
    under a calibrated model's); ``tag`` names the series in the count, which is set as the
    axes' title and returned.
    """
    pub = sub["published"].to_numpy(dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        sub = sub.assign(
            ratio=np.where(pub > 0, sub["simulated"].to_numpy(dtype=float) / pub, np.nan)
        )
    sub = sub[np.isfinite(sub["ratio"].to_numpy(dtype=float)) & (sub["ratio"] > 0)]
    ratio = sub["ratio"].to_numpy(dtype=float)
    if not faint:
        ax.axhspan(1 / RATIO_BAND, RATIO_BAND, color="C2", alpha=0.18, lw=0, label="within x1.5")
        ax.axhline(1.0, color="0.35", lw=0.8)
        for f in (2.0, 0.5):
            ax.axhline(f, color="0.45", lw=0.8, ls=":")
    grey = dict(color="0.55", mfc="none", zorder=2) if faint else {}
    ctrls = list(dict.fromkeys(sub["controller"]))
    n = max(len(ctrls), 1)
    if key is None:
        xs = {c: i for i, c in enumerate(ctrls)}
        for c in ctrls:
            g = sub[sub["controller"] == c]
            ax.plot([xs[c]] * len(g), g["ratio"], "D", color="C0", ms=6, ls="none", zorder=3)
        ax.set_xticks(range(len(ctrls)), ctrls, rotation=20, ha="right")
        ax.set_xlim(-0.6, len(ctrls) - 0.4)
        ax.set_xlabel("controller")
    else:
        xlabel, scale = axis_quantity(key, list(sub["row_value"])) if key else ("row value", 1.0)
        x_all = sub["row_value"].to_numpy(dtype=float) * scale
        log_x = log_axis(x_all)
        for i, c in enumerate(ctrls):
            g = sub[sub["controller"] == c].sort_values("row_value")
            x = g["row_value"].to_numpy(dtype=float) * scale
            # a small dodge per controller (1.5 % of a decade on a log axis)
            off = (i - (n - 1) / 2) * 0.015
            x = x * 10**off if log_x else x + off * (np.ptp(x_all) or 1.0)
            marker = _MARKERS[i % len(_MARKERS)]
            style = {"color": f"C{i}", "zorder": 3, **grey}
            ax.plot(x, g["ratio"], marker, ms=4.5, ls="none", **style)
        if log_x:
            ax.set_xscale("log")
            decade_ticks(ax.xaxis, x_all.min(), x_all.max())
        ax.set_xlabel(xlabel)
    ax.set_yscale("log")
    lo = min(float(ratio.min()) if ratio.size else 1.0, 1 / 3)
    hi = max(float(ratio.max()) if ratio.size else 1.0, 3.0)
    y0, y1 = ax.get_ylim() if faint or ax.get_title() else (lo, hi)
    lo, hi = min(lo, y0 * 1.3), max(hi, y1 / 1.3)
    ax.set_ylim(lo / 1.3, hi * 1.3)
    decade_ticks(ax.yaxis, lo, hi)
    ax.set_ylabel("simulated / thesis")
    inside = int((np.abs(np.log(ratio)) <= np.log(RATIO_BAND) * (1 + 1e-12)).sum())
    count = f"{inside} of {ratio.size} cells within x1.5" + (f" ({tag})" if tag else "")
    title = ax.get_title()
    ax.set_title(f"{title}; {count}" if title else count, fontsize="small")
    ax.grid(True, which="major", alpha=0.25)
    return count


def _comparison_lines(ax, sub: pd.DataFrame, key: str) -> None:
    xlabel, scale = axis_quantity(key, list(sub["row_value"])) if key else ("row value", 1.0)
    wide = sub.pivot_table(index="row_value", columns="controller", values="simulated")
    wide = wide[[c for c in dict.fromkeys(sub["controller"]) if c in wide.columns]]
    same = identical_to(wide)
    for i, (ctrl, g) in enumerate(sub.groupby("controller", sort=False)):
        g = g.sort_values("row_value")
        x = g["row_value"].to_numpy(dtype=float) * scale
        # hollow and dashed mean "thesis" here: a coinciding simulated curve gets crosses
        style = dict(color=f"C{i}", ls="-", marker="o", ms=5)
        if ctrl in same:
            style.update(marker="x", ms=10, mew=2, lw=0.8, zorder=3)
        ax.plot(
            x,
            g["simulated"],
            label=f"{coincide_label(str(ctrl), wide, same)} simulated",
            **style,
        )
        ax.plot(x, g["published"], "--o", color=f"C{i}", mfc="none", label=f"{ctrl} thesis")
    x = sub["row_value"].to_numpy(dtype=float) * scale
    if log_axis(x):
        ax.set_xscale("log")
        decade_ticks(ax.xaxis, x.min(), x.max())
    y = sub[["simulated", "published"]].to_numpy(dtype=float)
    y = y[np.isfinite(y) & (y > 0)]
    if y.size:
        ax.set_yscale("log")
        decade_ticks(ax.yaxis, y.min(), y.max())
    ax.set_xlabel(xlabel)


def _comparison_bars(ax, sub: pd.DataFrame) -> None:
    ctrls = list(dict.fromkeys(sub["controller"]))
    xs = np.arange(len(ctrls))
    first = sub.groupby("controller").first()
    ax.bar(xs - 0.2, first.loc[ctrls, "published"], 0.4, label="thesis", color="0.7")
    ax.bar(xs + 0.2, first.loc[ctrls, "simulated"], 0.4, label="simulated", color="C0")
    ax.set_xticks(xs, ctrls, rotation=20, ha="right")
    ax.set_xlim(-0.6, len(ctrls) - 0.4)
    ax.set_xlabel("controller")


# cache and parallel rendering
@dataclass
class Task:
    """One rendering job: ``fn(*args)`` writes ``outputs``; ``key`` describes its inputs.

    ``parts``, if given, are ``(fn, args, cost)`` jobs that together do what ``fn(*args)``
    does and may run in any order in different processes (the figures of one trace
    scenario): with ``jobs > 1`` they are scheduled one by one, so even a single task keeps
    every worker busy. ``cost`` (any unit, comparable between tasks) orders the jobs,
    largest first, so the last job to start is a small one.
    """

    outputs: list[Path]
    key: Any
    fn: Callable[..., Any]
    args: tuple = ()
    sidecar: Path | None = None
    parts: list[tuple[Callable[..., Any], tuple, float]] = field(default_factory=list)
    cost: float = 1.0
    digest: str = field(default="", init=False)

    def __post_init__(self) -> None:
        text = json.dumps(self.key, sort_keys=True, default=str)
        self.digest = hashlib.sha256((text + _code_hash()).encode()).hexdigest()
        if self.sidecar is None:
            out = self.outputs[0]
            self.sidecar = out.parent / ".hash" / f"{out.name}.hash"

    def fresh(self) -> bool:
        """True if every output exists and the sidecar holds this task's input hash."""
        return (
            all(p.is_file() for p in self.outputs)
            and self.sidecar.is_file()
            and self.sidecar.read_text().strip() == self.digest
        )


def _call(fn, args):
    return fn(*args)


def render(task: Task) -> bool:
    """Render ``task`` unless it is fresh; True if it was rendered."""
    return run_tasks([task]) == 1


def stale_units(tasks: list[Task]) -> tuple[list[Task], list[tuple]]:
    """The stale tasks (their sidecars removed) and their ``(fn, args, cost)`` jobs, longest
    first: the caller runs every job, then :func:`mark_rendered` the stale tasks."""
    stale = [t for t in tasks if not t.fresh()]
    for t in stale:
        t.sidecar.unlink(missing_ok=True)
    units = [p for t in stale for p in (t.parts or [(t.fn, t.args, t.cost)])]
    units.sort(key=lambda p: -p[2])  # longest first (LPT): a pool hands them out in order
    return stale, units


def mark_rendered(stale: list[Task]) -> None:
    """Write the sidecars of rendered tasks (after all of their jobs have run)."""
    for t in stale:
        t.sidecar.parent.mkdir(parents=True, exist_ok=True)
        t.sidecar.write_text(t.digest + "\n")


def run_tasks(tasks: list[Task], jobs: int = 1) -> int:
    """Render the tasks that are not fresh (``jobs`` worker processes); returns their number."""
    stale, units = stale_units(tasks)
    if jobs > 1 and len(units) > 1:
        ctx = multiprocessing.get_context("fork")
        pool = ProcessPoolExecutor(
            max_workers=min(jobs, len(units)),
            mp_context=ctx,
            initializer=worker_init,
            initargs=(os.getpid(),),
        )
        try:
            with signals_held():  # the first submit forks every worker
                results = pool.map(_call, [p[0] for p in units], [p[1] for p in units])
            list(results)
        except BaseException:
            # a signal or a failed figure: the workers are killed, not waited for (the
            # context manager's shutdown would draw every queued figure first)
            kill_pool(pool)
            raise
        pool.shutdown(wait=True)
    else:
        for t in stale:
            t.fn(*t.args)
    mark_rendered(stale)
    return len(stale)
