"""``adaptive_terms.png``: the adaptive terms W_i phi_i (Eq. 186), one panel per adaptive
controller, one row per feature (Figures 67-77).

The terms of one controller differ by ten to sixteen orders of magnitude (W phi of the
constant feature against that of a state), so each row is scaled to its own max
|W_i phi_i|, which its label gives, around its own zero line. One panel per controller
instead of one axes per term: each cell of the former grid (15 axes for three
controllers) cost about as much matplotlib work (ticks, layout) as a whole panel does now.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from npmdm_cli.report.figures.common import (
    Trace,
    fixed_layout,
    grid_axes,
    plot_line,
    plt,
    save,
    trace_label,
)

ROW_HALF = 0.36
"""Half-height of a row's trace, in rows: its peak reaches this far from its zero line."""


def _peak(term: np.ndarray) -> float:
    finite = np.abs(term[np.isfinite(term)])
    return float(finite.max()) if finite.size else float("nan")


def terms_figure(traces: list[Trace], title: str, path: Path) -> Path:
    """Draw ``adaptive_terms.png``: per controller, W_i phi_i of each feature, row by row."""
    features: list[str] = []
    for tr in traces:
        features += [f for f in tr.feature_labels if f not in features]
    nr, nc = len(features), len(traces)
    fig, axes = plt.subplots(
        1,
        nc,
        figsize=(1.6 + 3.4 * nc, 1.5 + 1.15 * nr),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    for ax, tr in zip(axes[0], traces, strict=True):
        ax.set_title(trace_label(tr), fontsize="medium", fontweight="bold")
        t = tr.data["t"]
        for i, feat in enumerate(features):
            y0 = nr - 1 - i  # the first feature on top
            ax.axhline(y0, color="0.55", lw=0.6, zorder=1)
            if feat not in tr.feature_labels:  # this controller has no such feature
                ax.text(0.5, y0, "(no such feature)", transform=ax.get_yaxis_transform(),
                        ha="center", va="center", fontsize="small", color="0.4")  # fmt: skip
                continue
            k = tr.feature_labels.index(feat)
            term = tr.data["u_ad_terms"][:, k]
            peak = _peak(term)
            if np.isfinite(peak) and peak > 0:
                plot_line(ax, t, y0 + ROW_HALF * term / peak, color=tr.color, lw=0.7, zorder=2)
                what = f"max |W\u03c6| = {peak:.3g}"
            else:
                what = "\u2261 0" if peak == 0 else "no finite value"
            ax.text(
                0.01,
                y0 + ROW_HALF + 0.03,
                f"W_{k + 1}\u00b7\u03c6_{k + 1} ({feat}): {what}",
                transform=ax.get_yaxis_transform(),
                va="bottom",  # above the row's trace, which it must not hide
                fontsize="small",
            )
        ax.set_xlabel("time t (s)")
    t0 = min(float(tr.data["t"][0]) for tr in traces)
    axes[0, 0].set_xlim(t0, max(float(tr.data["t"][-1]) for tr in traces))
    axes[0, 0].set_ylim(-0.55, nr - 0.45)
    axes[0, 0].set_yticks(range(nr), [f"{f}" for f in reversed(features)])
    axes[0, 0].set_ylabel("feature (each row scaled to its own max)")
    grid_axes(axes)
    for ax in axes[0]:
        ax.grid(False, axis="y")  # the rows' zero lines stand for it
    fig.suptitle(f"{title}\nW_i \u03c6_i / max |W_i \u03c6_i| per row (u is unitless)")
    fixed_layout(fig, axes)
    return save(fig, path)
