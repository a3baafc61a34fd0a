"""``uncertainty.png``: the ideal matched uncertainty (Eq. 45, 75-77) against the estimate
u_ad, one panel per adaptive controller (Figures 14, 20, 26).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from npmdm_cli.report.figures.common import (
    U_UNIT,
    Trace,
    fixed_layout,
    grid_axes,
    plot_line,
    plt,
    save,
    shade,
    trace_label,
)


def rms(a: np.ndarray) -> float:
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a**2))) if a.size else float("nan")


def uncertainty_figure(traces: list[Trace], title: str, path: Path, window=None) -> Path:
    n = len(traces)
    fig, axes = plt.subplots(n, 1, figsize=(11, 0.6 + 2.5 * n), sharex=True, squeeze=False)
    for ax, tr in zip(axes[:, 0], traces, strict=True):
        t, ideal, est = tr.data["t"], tr.data["delta_ideal"], tr.data["u_ad"]
        plot_line(ax, t, ideal, color="k", lw=1.0, label=f"ideal \u0394 (RMS {rms(ideal):.3g})")
        plot_line(
            ax, t, est, color=tr.color, lw=0.8, alpha=0.85, label=f"u_ad (RMS {rms(est):.3g})"
        )
        ax.set_ylabel(f"matched uncertainty {U_UNIT}")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        ax.legend(
            loc="center left",
            bbox_to_anchor=(1.01, 0.5),
            fontsize="small",
            title=trace_label(tr),
            title_fontsize="medium",
        )
    axes[-1, 0].set_xlabel("time t (s)")
    shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces))
    grid_axes(axes)
    fig.suptitle(title)
    fixed_layout(fig, axes)
    return save(fig, path)
