"""``control.png``: u, u_n, u_ad and u_dob, controllers overlaid (Figures 21, 40-41, 56)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from npmdm_cli.report.figures.common import (
    U_UNIT,
    Trace,
    fixed_layout,
    grid_axes,
    mark_events,
    plot_line,
    plt,
    save,
    shade,
    trace_label,
)

_CONTROL_SIGNALS = (
    ("u", "u: total"),
    ("u_n", "u_n: nominal (PI-SFC + FF)"),
    ("u_ad", "u_ad: adaptive"),
    ("u_dob", "u_dob: DOB"),
)


def control_figure(traces: list[Trace], title: str, path: Path, window=None, events=()) -> Path:
    """Draw ``control.png``; ``events`` (``(t, label)``) are marked on every axis."""

    def nonzero(name):
        return any(np.nanmax(np.abs(tr.data[name]), initial=0.0) > 0 for tr in traces)

    rows = [(k, lbl) for k, lbl in _CONTROL_SIGNALS if k == "u" or nonzero(k)]
    absent = [k for k, _ in _CONTROL_SIGNALS if k not in {r[0] for r in rows}]
    fig, axes = plt.subplots(
        len(rows),
        1,
        figsize=(11, 0.9 + 2.1 * len(rows)),
        sharex=True,
        squeeze=False,
    )
    for ax, (key, lbl) in zip(axes[:, 0], rows, strict=True):
        for tr in traces:
            plot_line(ax, tr.data["t"], tr.data[key], color=tr.color, lw=0.7, alpha=0.85)
        ax.set_ylabel(f"{key} {U_UNIT}")
        ax.set_title(lbl, fontsize="medium", loc="left")
    for tr in traces:
        axes[0, 0].plot([], [], color=tr.color, label=trace_label(tr))
    axes[-1, 0].set_xlabel("time t (s)")
    shade(axes[:, 0], window, max(float(tr.data["t"][-1]) for tr in traces), label=True)
    mark_events(axes[:, 0], list(events), label=True)
    grid_axes(axes)
    legend = fig.legend(loc="lower center", ncols=min(6, len(traces)), fontsize="small")
    note = f"  ({', '.join(absent)} \u2261 0 for every controller: not drawn)" if absent else ""
    fig.suptitle(title + note)
    fixed_layout(fig, axes, legend)
    return save(fig, path)
