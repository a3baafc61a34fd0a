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
    the adaptive terms W_i phi_i (Eq. 186), one column per adaptive controller, one row
    per feature (Figures 67-77).
``uncertainty.png``
    the ideal matched uncertainty (Eq. 45, 75-77) against the estimate u_ad, one panel per
    adaptive controller (Figures 14, 20, 26).

The metric window (``metrics.window_s``) is shaded on every time plot. A scenario's figures
are redrawn only when its inputs change (its runs' records and trace files, the window, the
plotting code): the hash of the inputs is kept in ``plots/.hash/traces/<scenario_slug>.hash``.

The figures about weights are written only if some controller of the scenario has
features. Long traces are drawn through a min/max envelope (a few thousand points per
line), so peaks and noise bands stay visible. At most :data:`MAX_SCENARIOS` scenarios are
drawn, evenly spread over the sorted swept values (first and last included).
"""

from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from npmdm_cli.report.plots import Task, decade_ticks, run_tasks  # noqa: E402

__all__ = [
    "MAX_SCENARIOS",
    "TRACE_FIGURES",
    "Scenario",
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

DPI = 120
NM = 1e9
ZOOM_SKIP = 0.10
"""Fraction of the run left out of the zoomed error panel (the start transient)."""
ENVELOPE_BINS = 2000
U_UNIT = "(-)"
"""u is the dSPACE output, unitless (the coil current is k_r u; see plant.py)."""

_NEEDED = ("t", "e", "u", "u_n", "u_ad", "u_dob", "W", "u_ad_terms", "delta_ideal", "features")
_CONTROL_SIGNALS = (
    ("u", "u: total"),
    ("u_n", "u_n: nominal (PI-SFC + FF)"),
    ("u_ad", "u_ad: adaptive"),
    ("u_dob", "u_dob: DOB"),
)


@dataclass
class Scenario:
    """One combination of swept values and the runs of it that kept traces."""

    slug: str
    label: str
    values: dict[str, object]
    runs: pd.DataFrame = field(repr=False)


@dataclass
class _Trace:
    controller: str
    color: str
    status: str
    rmse_nm: float
    max_error_nm: float
    data: dict[str, np.ndarray]

    @property
    def features(self) -> list[str]:
        return [str(f) for f in self.data["features"]]

    @property
    def feature_labels(self) -> list[str]:
        """Feature names made unique: a repeated name gets "#2", "#3" (e.g. x~ of Eq. 135)."""
        seen: dict[str, int] = {}
        out = []
        for name in self.features:
            seen[name] = seen.get(name, 0) + 1
            out.append(name if seen[name] == 1 else f"{name} #{seen[name]}")
        return out

    @property
    def adaptive(self) -> bool:
        return len(self.features) > 0 and self.data["W"].ndim == 2 and self.data["W"].shape[1] > 0


# ----- scenarios ---------------------------------------------------------------------------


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
            label=", ".join(f"{k} = {_fmt_value(v)}" for k, v in zip(keys, combo, strict=True))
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


def _load_traces(results_dir: Path, scenario: Scenario, controllers: list[str]) -> list[_Trace]:
    runs = scenario.runs
    order = {c: i for i, c in enumerate(controllers)}
    extra = [c for c in runs["controller"].drop_duplicates() if c not in order]
    for c in extra:
        order[c] = len(order)
    traces = []
    for _, row in sorted(runs.iterrows(), key=lambda r: order[r[1]["controller"]]):
        with np.load(results_dir / "traces" / f"{row['run_key']}.npz", allow_pickle=False) as z:
            data = {k: z[k] for k in _NEEDED if k in z.files}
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
            _Trace(
                controller=str(row["controller"]),
                color=f"C{order[row['controller']] % 10}",
                status=str(row.get("status", "ok")),
                rmse_nm=float(row.get("rmse_nm", np.nan)),
                max_error_nm=float(row.get("max_error_nm", np.nan)),
                data=data,
            )
        )
    return traces


# ----- drawing helpers ---------------------------------------------------------------------


def _envelope(t: np.ndarray, y: np.ndarray, bins: int = ENVELOPE_BINS):
    """At most ``2 bins`` points of (t, y): each bin's min and max, in time order."""
    n = len(y)
    if n <= 2 * bins:
        return t, y
    k = math.ceil(n / bins)
    rows = math.ceil(n / k)
    pad = rows * k - n
    yf = np.asarray(y, dtype=float)
    lo = np.where(np.isfinite(yf), yf, np.inf)
    hi = np.where(np.isfinite(yf), yf, -np.inf)
    lo = np.pad(lo, (0, pad), constant_values=np.inf).reshape(rows, k)
    hi = np.pad(hi, (0, pad), constant_values=-np.inf).reshape(rows, k)
    base = np.arange(rows)[:, None] * k
    idx = np.concatenate(
        [base + lo.argmin(axis=1)[:, None], base + hi.argmax(axis=1)[:, None]], axis=1
    )
    idx = np.sort(np.minimum(idx, n - 1), axis=1).ravel()
    return t[idx], yf[idx]


def _line(ax, t, y, **kw):
    tt, yy = _envelope(t, y)
    return ax.plot(tt, yy, **kw)


def _title(experiment: str, scenario: Scenario, what: str) -> str:
    return f"{experiment}: {what}\n{scenario.label}"


def _label(tr: _Trace, with_metrics: bool = False) -> str:
    text = tr.controller
    if with_metrics and np.isfinite(tr.rmse_nm):
        text += f"  (RMSE {tr.rmse_nm:.3g} nm, max {tr.max_error_nm:.3g} nm)"
    if tr.status != "ok":
        text += f" [{tr.status}]"
    return text


def _save(fig, path: Path) -> Path:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=DPI)
    finally:
        plt.close(fig)
    return path


def _grid_axes(axes) -> None:
    for ax in np.atleast_1d(axes).ravel():
        ax.grid(True, which="major", alpha=0.3)


WINDOW_COLOR = "#f2c14e"


def _shade(axes, window: tuple[float, float | None] | None, t_end: float, label: bool = False):
    """Shade the metric window ``[t0, t1]`` (``t1`` None: to the end) on time axes."""
    if window is None:
        return
    t0, t1 = float(window[0]), float(t_end if window[1] is None else window[1])
    for k, ax in enumerate(np.atleast_1d(axes).ravel()):
        if not ax.axison:
            continue
        ax.axvspan(
            t0,
            t1,
            color=WINDOW_COLOR,
            alpha=0.16,
            lw=0,
            zorder=0,
            label=f"metric window {t0:g}–{t1:g} s" if label and k == 0 else None,
        )


# ----- the figures -------------------------------------------------------------------------


def _moving_rms(t: np.ndarray, e: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Centred moving RMS over ``width`` samples (non-finite samples count as missing)."""
    ok = np.isfinite(e)
    if len(e) < width or width < 1:
        return t[:0], e[:0]
    c2 = np.concatenate([[0.0], np.cumsum(np.where(ok, e, 0.0) ** 2)])
    cn = np.concatenate([[0], np.cumsum(ok)])
    n = cn[width:] - cn[:-width]
    with np.errstate(invalid="ignore", divide="ignore"):
        rms = np.sqrt((c2[width:] - c2[:-width]) / n)
    return t[width // 2 : width // 2 + len(rms)], rms


def _error_figure(traces: list[_Trace], title: str, ylabel: str, path: Path, window=None) -> Path:
    fig, (ax_full, ax_zoom, ax_rms) = plt.subplots(
        3,
        1,
        figsize=(11, 8.6),
        layout="constrained",
        gridspec_kw={"height_ratios": [1.0, 1.0, 0.75]},
    )
    t_end = max(float(tr.data["t"][-1]) for tr in traces)
    t_start = min(float(tr.data["t"][0]) for tr in traces)
    w0 = float(window[0]) if window is not None else 0.0
    t_zoom = w0 if w0 > t_start else t_start + ZOOM_SKIP * (t_end - t_start)
    n_max = max(len(tr.data["t"]) for tr in traces)
    width = max(5, n_max // 100)
    dt = (t_end - t_start) / max(1, n_max - 1)
    n = len(traces)
    rms_all = []
    for j, tr in enumerate(traces):
        t, e = tr.data["t"], tr.data["e"] * NM
        kw = dict(color=tr.color, lw=0.7, alpha=0.8)
        _line(ax_full, t, e, label=_label(tr, with_metrics=True), **kw)
        keep = t >= t_zoom
        if keep.any():
            _line(ax_zoom, t[keep], e[keep], **kw)
        tm, rms = _moving_rms(t, e, width)
        if tm.size:
            # widest first: coinciding curves stay visible as coloured edges
            _line(ax_rms, tm, rms, color=tr.color, lw=0.8 + 2.0 * (n - 1 - j) / max(1, n - 1))
            rms_all.append(rms[tm >= t_zoom])
    _shade((ax_full, ax_zoom, ax_rms), window, t_end, label=True)
    ax_full.set_title("whole run", fontsize="medium")
    what = "over the metric window" if w0 > t_start else f"without the first {ZOOM_SKIP:.0%}"
    ax_zoom.set_title(f"{what} (start transient left out), t ≥ {t_zoom:.3g} s", fontsize="medium")
    ax_rms.set_title(
        f"moving RMS of e over {width * dt:.3g} s (1 % of the run), log scale", fontsize="medium"
    )
    for ax in (ax_full, ax_zoom, ax_rms):
        ax.set_xlabel("time t (s)")
        ax.set_ylabel(ylabel)
    ax_rms.set_ylabel("RMS of e (nm)")
    ax_full.set_xlim(t_start, t_end)
    ax_zoom.set_xlim(t_zoom, t_end)
    ax_rms.set_xlim(t_start, t_end)
    floor = _log_floor(rms_all)
    if floor is not None:
        ax_rms.set_yscale("log")
        top = max((np.nanmax(r) for r in rms_all if np.isfinite(r).any()), default=np.nan)
        # the start transient may rise far above: the limits follow the signal after it
        if np.isfinite(top) and top > floor:
            ax_rms.set_ylim(floor, top * 3)
            decade_ticks(ax_rms.yaxis, floor, top * 3)
    _grid_axes((ax_full, ax_zoom, ax_rms))
    fig.legend(loc="outside lower center", ncols=n if n <= 3 else 2, fontsize="small")
    fig.suptitle(title)
    return _save(fig, path)


def _log_floor(values: list[np.ndarray]) -> float | None:
    """A lower y-limit that cuts the spikes of zero crossings but keeps the bands."""
    lows = []
    for a in values:
        a = a[np.isfinite(a) & (a > 0)]
        if a.size:
            lows.append(np.percentile(a, 1.0))
    if not lows:
        return None
    return 10.0 ** math.floor(math.log10(min(lows)))


def _weights_figure(traces: list[_Trace], title: str, path: Path, window=None) -> Path:
    n = len(traces)
    fig, axes = plt.subplots(
        n, 1, figsize=(11, 0.6 + 2.6 * n), sharex=True, layout="constrained", squeeze=False
    )
    for ax, tr in zip(axes[:, 0], traces, strict=True):
        t, w = tr.data["t"], np.abs(tr.data["W"])
        skip = max(1, len(t) // 100)  # weights start at zero: ignore the first 1 % for limits
        mags = []
        for i, name in enumerate(tr.feature_labels):
            style = dict(color=f"C{i % 10}", ls="-" if i < 10 else "--")
            wi = np.where(w[:, i] > 0, w[:, i], np.nan)
            if np.isfinite(wi).any():
                _line(ax, t, wi, lw=0.8, label=f"|W_{i + 1}|  ({name})", **style)
                mags.append(wi[skip:])
            else:
                ax.plot([], [], label=f"|W_{i + 1}|  ({name}) \u2261 0", **style)
        if mags:
            ax.set_yscale("log")
            floor = _log_floor(mags)
            top = max(np.nanmax(m) for m in mags if np.isfinite(m).any())
            if floor is not None and np.isfinite(top) and top > floor:
                ax.set_ylim(floor, top * 3)
                decade_ticks(ax.yaxis, floor, top * 3)
        else:
            ax.text(0.5, 0.5, "all weights are zero", transform=ax.transAxes, ha="center")
        ax.set_title(_label(tr), fontsize="medium", loc="left")
        ax.set_ylabel("|W_i| (-)")
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    axes[-1, 0].set_xlabel("time t (s)")
    _shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces))
    _grid_axes(axes)
    fig.suptitle(title)
    return _save(fig, path)


def _control_figure(traces: list[_Trace], title: str, path: Path, window=None) -> Path:
    def nonzero(name):
        return any(np.nanmax(np.abs(tr.data[name]), initial=0.0) > 0 for tr in traces)

    rows = [(k, lbl) for k, lbl in _CONTROL_SIGNALS if k == "u" or nonzero(k)]
    absent = [k for k, _ in _CONTROL_SIGNALS if k not in {r[0] for r in rows}]
    fig, axes = plt.subplots(
        len(rows),
        1,
        figsize=(11, 0.9 + 2.1 * len(rows)),
        sharex=True,
        layout="constrained",
        squeeze=False,
    )
    for ax, (key, lbl) in zip(axes[:, 0], rows, strict=True):
        for tr in traces:
            _line(ax, tr.data["t"], tr.data[key], color=tr.color, lw=0.7, alpha=0.85)
        ax.set_ylabel(f"{key} {U_UNIT}")
        ax.set_title(lbl, fontsize="medium", loc="left")
    for tr in traces:
        axes[0, 0].plot([], [], color=tr.color, label=_label(tr))
    axes[-1, 0].set_xlabel("time t (s)")
    _shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces), label=True)
    _grid_axes(axes)
    fig.legend(loc="outside lower center", ncols=min(6, len(traces)), fontsize="small")
    note = f"  ({', '.join(absent)} \u2261 0 for every controller: not drawn)" if absent else ""
    fig.suptitle(title + note)
    return _save(fig, path)


def _terms_figure(traces: list[_Trace], title: str, path: Path) -> Path:
    features: list[str] = []
    for tr in traces:
        features += [f for f in tr.feature_labels if f not in features]
    nr, nc = len(features), len(traces)
    fig, axes = plt.subplots(
        nr,
        nc,
        figsize=(1.2 + 3.4 * nc, 0.9 + 1.9 * nr),
        sharex=True,
        layout="constrained",
        squeeze=False,
    )
    for j, tr in enumerate(traces):
        axes[0, j].set_title(_label(tr), fontsize="medium", pad=16, fontweight="bold")
        for i, feat in enumerate(features):
            ax = axes[i, j]
            if feat not in tr.feature_labels:
                ax.set_axis_off()  # this controller has no such feature: a blank cell
                continue
            k = tr.feature_labels.index(feat)
            _line(ax, tr.data["t"], tr.data["u_ad_terms"][:, k], color=tr.color, lw=0.7)
            ax.text(
                0.02,
                0.95,
                f"W_{k + 1}\u00b7\u03c6_{k + 1} ({feat})",
                transform=ax.transAxes,
                va="top",
                fontsize="small",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8),
            )
            if j == 0 or features[i] not in traces[j - 1].feature_labels:
                ax.set_ylabel(f"term {U_UNIT}")
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    for j, tr in enumerate(traces):  # x labels under each column's last drawn panel
        last = max(i for i, f in enumerate(features) if f in tr.feature_labels)
        axes[last, j].set_xlabel("time t (s)")
        axes[last, j].xaxis.set_tick_params(labelbottom=True)
    _grid_axes(axes)
    fig.suptitle(title)
    return _save(fig, path)


def _rms(a: np.ndarray) -> float:
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a**2))) if a.size else float("nan")


def _uncertainty_figure(traces: list[_Trace], title: str, path: Path, window=None) -> Path:
    n = len(traces)
    fig, axes = plt.subplots(
        n, 1, figsize=(11, 0.6 + 2.5 * n), sharex=True, layout="constrained", squeeze=False
    )
    for ax, tr in zip(axes[:, 0], traces, strict=True):
        t, ideal, est = tr.data["t"], tr.data["delta_ideal"], tr.data["u_ad"]
        _line(ax, t, ideal, color="k", lw=1.0, label=f"ideal \u0394 (RMS {_rms(ideal):.3g})")
        _line(ax, t, est, color=tr.color, lw=0.8, alpha=0.85, label=f"u_ad (RMS {_rms(est):.3g})")
        ax.set_ylabel(f"matched uncertainty {U_UNIT}")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        ax.legend(
            loc="center left",
            bbox_to_anchor=(1.01, 0.5),
            fontsize="small",
            title=_label(tr),
            title_fontsize="medium",
        )
    axes[-1, 0].set_xlabel("time t (s)")
    _shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces))
    _grid_axes(axes)
    fig.suptitle(title)
    return _save(fig, path)


# ----- entry point -------------------------------------------------------------------------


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
    }


def render_scenario(results_dir: Path, sc: Scenario, ctx: dict) -> list[Path]:
    """Draw the figures of one scenario into ``plots/traces/<slug>/`` (emptied first)."""
    out = results_dir / "plots" / "traces" / sc.slug
    if out.is_dir():
        shutil.rmtree(out)
    traces = _load_traces(results_dir, sc, ctx["controllers"])
    if not traces:
        return []
    exp, window = ctx["experiment"], ctx["window"]
    written = [
        _error_figure(
            traces, _title(exp, sc, "tracking error"), ctx["ylabel"], out / "error.png", window
        )
    ]
    adaptive = [tr for tr in traces if tr.adaptive]
    if adaptive:
        written.append(
            _weights_figure(
                adaptive, _title(exp, sc, "adaptive weights"), out / "weights.png", window
            )
        )
    written.append(
        _control_figure(traces, _title(exp, sc, "control signals"), out / "control.png", window)
    )
    if adaptive:
        written.append(
            _terms_figure(
                adaptive,
                _title(exp, sc, "adaptive terms W_i \u03c6_i (Eq. 186)"),
                out / "adaptive_terms.png",
            )
        )
        written.append(
            _uncertainty_figure(
                adaptive,
                _title(exp, sc, "ideal vs estimated matched uncertainty"),
                out / "uncertainty.png",
                window,
            )
        )
    return written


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
                key={"ctx": ctx, "label": sc.label, "files": files},
                fn=render_scenario,
                args=(results_dir, sc, ctx),
                sidecar=results_dir / "plots" / ".hash" / "traces" / f"{sc.slug}.hash",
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
