"""What every trace figure shares: a run's loaded trace, the envelope, labels, shading, saving.

Used by the figure modules of :mod:`npmdm_cli.report.figures`; see
:mod:`npmdm_cli.report.traces` for the figures and where they are written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from npmdm_cli.report.plots import save_png  # noqa: E402

DPI = 120
PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNGs: 6 (PIL's default) takes about twice as long for ~10 % less
size (measured on error.png and adaptive_terms.png at 120 dpi)."""
NM = 1e9
ZOOM_SKIP = 0.10
"""Fraction of the run left out of the zoomed error panel (the start transient)."""
ENVELOPE_BINS = 2000
U_UNIT = "(-)"
"""u is the dSPACE output, unitless (the coil current is k_r u; see plant.py)."""

WINDOW_COLOR = "#f2c14e"


@dataclass
class Trace:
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


def envelope(t: np.ndarray, y: np.ndarray, bins: int = ENVELOPE_BINS):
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


def plot_line(ax, t, y, **kw):
    tt, yy = envelope(t, y)
    return ax.plot(tt, yy, **kw)


def trace_label(tr: Trace, with_metrics: bool = False) -> str:
    text = tr.controller
    if with_metrics and np.isfinite(tr.rmse_nm):
        text += f"  (RMSE {tr.rmse_nm:.3g} nm, max {tr.max_error_nm:.3g} nm)"
    if tr.status != "ok":
        text += f" [{tr.status}]"
    return text


def save(fig, path: Path) -> Path:
    """Write ``fig`` as a PNG of :data:`DPI` and close it.

    The layout engine (constrained) runs once (:func:`npmdm_cli.report.plots.save_png`);
    a plain savefig would also draw the whole figure once without output to lay it out,
    which is a quarter to a third of the drawing time of these many-axes figures.
    """
    try:
        save_png(fig, path, dpi=DPI, compress_level=PNG_COMPRESS_LEVEL)
    finally:
        plt.close(fig)
    return path


def grid_axes(axes) -> None:
    for ax in np.atleast_1d(axes).ravel():
        ax.grid(True, which="major", alpha=0.3)


def shade(axes, window: tuple[float, float | None] | None, t_end: float, label: bool = False):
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


EVENT_COLOR = "#7a1f5c"


def scenario_events(resolved_config: dict) -> list[tuple[float, str]]:
    """``(t, label)`` of a scenario's events (``scenario.events`` of the resolved config).

    A plant change is labelled by its parameter, an outlier burst and a dropout by their
    kind; the list is empty without a scenario (issue 12 robustness configs).
    """
    events = ((resolved_config or {}).get("scenario") or {}).get("events") or []
    out = []
    for ev in events:
        if not isinstance(ev, dict) or "at_s" not in ev:
            continue
        kind = ev.get("kind", "")
        label = str(ev.get("parameter", kind)) if kind == "plant" else str(kind)
        out.append((float(ev["at_s"]), label))
    return sorted(out)


def mark_events(axes, events: list[tuple[float, str]], label: bool = False) -> None:
    """A dashed vertical line at each scenario event, labelled once in the legend."""
    for k, ax in enumerate(np.atleast_1d(axes).ravel()):
        if not ax.axison:
            continue
        for t, what in events:
            ax.axvline(
                t, color=EVENT_COLOR, ls="--", lw=0.9, alpha=0.8, zorder=1,
                label=f"event at {t:g} s: {what}" if label and k == 0 else None,
            )  # fmt: skip


def log_floor(values: list[np.ndarray]) -> float | None:
    """A lower y-limit that cuts the spikes of zero crossings but keeps the bands."""
    lows = []
    for a in values:
        a = a[np.isfinite(a) & (a > 0)]
        if a.size:
            lows.append(np.percentile(a, 1.0))
    if not lows:
        return None
    return 10.0 ** math.floor(math.log10(min(lows)))
