"""``weights.png``: |W_i(t)| on a log axis, one panel per adaptive controller (Figures 11-13,
17-19, 30-32).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from npmdm_cli.report.axes import decade_ticks
from npmdm_cli.report.figures.common import (
    Trace,
    fixed_layout,
    grid_axes,
    log_floor,
    plot_line,
    plt,
    save,
    shade,
    trace_label,
)


def weights_figure(traces: list[Trace], title: str, path: Path, window=None) -> Path:
    n = len(traces)
    fig, axes = plt.subplots(n, 1, figsize=(11, 0.6 + 2.6 * n), sharex=True, squeeze=False)
    for ax, tr in zip(axes[:, 0], traces, strict=True):
        t, w = tr.data["t"], np.abs(tr.data["W"])
        skip = max(1, len(t) // 100)  # weights start at zero: ignore the first 1 % for limits
        mags = []
        for i, name in enumerate(tr.feature_labels):
            style = dict(color=f"C{i % 10}", ls="-" if i < 10 else "--")
            wi = np.where(w[:, i] > 0, w[:, i], np.nan)
            if np.isfinite(wi).any():
                plot_line(ax, t, wi, lw=0.8, label=f"|W_{i + 1}|  ({name})", **style)
                mags.append(wi[skip:])
            else:
                ax.plot([], [], label=f"|W_{i + 1}|  ({name}) \u2261 0", **style)
        if mags:
            ax.set_yscale("log")
            floor = log_floor(mags)
            top = max(np.nanmax(m) for m in mags if np.isfinite(m).any())
            if floor is not None and np.isfinite(top) and top > floor:
                ax.set_ylim(floor, top * 3)
                decade_ticks(ax.yaxis, floor, top * 3)
        else:
            ax.text(0.5, 0.5, "all weights are zero", transform=ax.transAxes, ha="center")
        ax.set_title(trace_label(tr), fontsize="medium", loc="left")
        ax.set_ylabel("|W_i| (-)")
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    axes[-1, 0].set_xlabel("time t (s)")
    shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces))
    grid_axes(axes)
    fig.suptitle(title)
    fixed_layout(fig, axes)
    return save(fig, path)
