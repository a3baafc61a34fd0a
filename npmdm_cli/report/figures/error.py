"""``error.png``: the tracking error e(t), over the metric window, and its moving RMS.

One line per controller (Figures 10, 16, 29, 33-35, 49-52 of the thesis); the moving RMS
on a log axis, so the start transient does not swamp it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from npmdm_cli.report.axes import decade_ticks
from npmdm_cli.report.figures.common import (
    NM,
    ZOOM_SKIP,
    Trace,
    fixed_layout,
    grid_axes,
    log_floor,
    mark_events,
    plot_line,
    plt,
    save,
    shade,
    trace_label,
)


def moving_rms(t: np.ndarray, e: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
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


def error_figure(
    traces: list[Trace], title: str, ylabel: str, path: Path, window=None, events=()
) -> Path:
    """Draw ``error.png``; ``events`` (``(t, label)``) are marked on every axis."""
    fig, (ax_full, ax_zoom, ax_rms) = plt.subplots(
        3,
        1,
        figsize=(11, 8.6),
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
        plot_line(ax_full, t, e, label=trace_label(tr, with_metrics=True), **kw)
        keep = t >= t_zoom
        if keep.any():
            plot_line(ax_zoom, t[keep], e[keep], **kw)
        tm, rms = moving_rms(t, e, width)
        if tm.size:
            # widest first: coinciding curves stay visible as coloured edges
            plot_line(ax_rms, tm, rms, color=tr.color, lw=0.8 + 2.0 * (n - 1 - j) / max(1, n - 1))
            rms_all.append(rms[tm >= t_zoom])
    shade((ax_full, ax_zoom, ax_rms), window, t_end, label=True)
    mark_events((ax_full, ax_zoom, ax_rms), list(events), label=True)
    # traces keep every n-th sample: their peaks can sit below the legend's max, which the
    # metrics take from every sample (users read the two as a contradiction otherwise)
    ax_full.set_title(
        f"whole run (trace: one point per {dt * 1e3:.3g} ms; the legend's max and RMSE use "
        "every sample of the metric window)",
        fontsize="medium",
    )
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
    floor = log_floor(rms_all)
    if floor is not None:
        ax_rms.set_yscale("log")
        top = max((np.nanmax(r) for r in rms_all if np.isfinite(r).any()), default=np.nan)
        # the start transient may rise far above: the limits follow the signal after it
        if np.isfinite(top) and top > floor:
            ax_rms.set_ylim(floor, top * 3)
            decade_ticks(ax_rms.yaxis, floor, top * 3)
    grid_axes((ax_full, ax_zoom, ax_rms))
    legend = fig.legend(loc="lower center", ncols=n if n <= 3 else 2, fontsize="small")
    fig.suptitle(title)
    fixed_layout(fig, [[ax_full], [ax_zoom], [ax_rms]], legend)
    return save(fig, path)
