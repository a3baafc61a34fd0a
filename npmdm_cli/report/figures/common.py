"""What every trace figure shares: a run's loaded trace, the envelope, labels, shading, saving.

Used by the figure modules of :mod:`npmdm_cli.report.figures`; see
:mod:`npmdm_cli.report.traces` for the figures and where they are written.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from npmdm_cli.study.records import file_mode  # noqa: E402

DPI = 120
PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNGs: 6 (PIL's default) takes about twice as long for ~10 % less
size (measured on error.png and adaptive_terms.png at 120 dpi)."""
NM = 1e9
ZOOM_SKIP = 0.10
"""Fraction of the run left out of the zoomed error panel (the start transient)."""
ENVELOPE_BINS = 1200
"""Bins of a line's min/max envelope: about one per pixel column of the widest axes (9.5 in
at :data:`DPI` 120, 1140 px), so the drawn band is the same as with more. The Agg path
drawing grows with the points of a noisy line: 2000 bins took about 2 CPU-s more over the
catalogue's 55 figures."""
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

    The figures are laid out by :func:`fixed_layout` (no layout engine), so savefig
    draws once; with an engine, :func:`save_png` would run it once.
    """
    try:
        save_png(fig, path, dpi=DPI, compress_level=PNG_COMPRESS_LEVEL)
    finally:
        plt.close(fig)
    return path


def save_png(fig, path: Path, dpi: int = DPI, compress_level: int | None = None) -> Path:
    """Write ``fig`` as a PNG, running its layout engine (constrained) only once.

    ``savefig`` on a figure with a layout engine first draws the whole figure without
    output, only to lay it out; here the engine is run directly and then removed (None,
    not ``"none"``, which would leave a placeholder engine and keep that extra draw). The
    pixels are those of a plain ``savefig``. The figure is not closed.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    engine = fig.get_layout_engine()
    if engine is not None:
        fig.set_dpi(dpi)  # lay out at the output resolution, as savefig does
        engine.execute(fig)
        fig.set_layout_engine(None)
    pil = {} if compress_level is None else {"compress_level": compress_level}
    # a temporary file and a rename: a reader (or a second command drawing the same file)
    # never sees half a PNG
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, file_mode())  # mkstemp alone would make it 0600
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=dpi, pil_kwargs=pil)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


LAYOUT_PAD_IN = 0.08
"""Gap (inches) between a figure's edge, its title, its legend and the axes' decorations."""


def _text_extent(fig, renderer, text: str, x: float = 0.0, y: float = 0.0, **props):
    """Pixel extent (a Bbox) of ``text`` drawn at pixel (``x``, ``y``) with ``props``
    (a scratch Text, never added to the figure)."""
    box = Text(x, y, text, **props)
    box.set_figure(fig)
    return box.get_window_extent(renderer)


def _text_box(fig, renderer, text: str, **props) -> tuple[float, float]:
    """(width, height) in pixels of ``text`` drawn with ``props`` (a scratch Text)."""
    if not text:
        return 0.0, 0.0
    ext = _text_extent(fig, renderer, text, **props)
    return ext.width, ext.height


def _tick_texts(axis, which: str) -> list[tuple[float, str]] | None:
    """``(location, label)`` of ``axis``'s major ticks in its view; None where labels are off."""
    params = axis.get_tick_params()
    if not axis.get_visible() or not params.get(f"label{which}", True):
        return None
    lo, hi = sorted(axis.get_view_interval())
    span = (hi - lo) * 1e-9
    locs = [x for x in axis.get_major_locator()() if lo - span <= x <= hi + span]
    return list(zip(locs, axis.get_major_formatter().format_ticks(locs), strict=True))


def _slanted_xticks(ax, renderer) -> tuple[float, float, float] | None:
    """Pixels the x tick labels reach left and right of ``ax`` and below its tick marks,
    when they are rotated or not centred on their ticks (the controller names of a bar
    chart, ``set_xticks(..., rotation=20, ha="right")``); None for plain labels.

    Such a label can reach past the axes' left edge by most of its length, where a centred
    one reaches past by half its width at most, so each is measured at its tick's position
    (the axes' current one: :func:`fixed_layout` measures twice). Its props are those of the
    first tick's label, which ``set_ticklabels`` gives every tick.
    """
    label = ax.xaxis.majorTicks[0].label1
    rotation, ha = label.get_rotation(), label.get_horizontalalignment()
    if rotation % 360 == 0 and ha == "center":
        return None
    labels = _tick_texts(ax.xaxis, "bottom")
    if not labels:
        return 0.0, 0.0, 0.0
    rc = matplotlib.rcParams
    y = ax.bbox.y0 - (rc["xtick.major.size"] + rc["xtick.major.pad"]) * ax.figure.dpi / 72.0
    props = dict(
        fontsize=rc["xtick.labelsize"],
        rotation=rotation,
        ha=ha,
        va=label.get_verticalalignment(),
        rotation_mode=label.get_rotation_mode(),
    )
    xs = ax.get_xaxis_transform().transform([(loc, 0.0) for loc, _ in labels])[:, 0]
    boxes = [
        _text_extent(ax.figure, renderer, s, x, y, **props)
        for x, (_, s) in zip(xs, labels, strict=True)
        if s
    ]
    if not boxes:
        return 0.0, 0.0, 0.0
    left = max(0.0, ax.bbox.x0 - min(b.x0 for b in boxes))
    right = max(0.0, max(b.x1 for b in boxes) - ax.bbox.x1)
    return left, right, max(b.height for b in boxes)


def _tick_labels(axis, renderer, which: str) -> tuple[float, float, float]:
    """Max width and height (pixels) of ``axis``'s major tick labels, and its offset text's
    height; 0 where labels are off.

    The labels are formatted from the locator without creating the axis's Tick artists:
    the draw creates them once, and a measurement through them (``get_tightbbox``) costs
    as much as that draw's tick work again.
    """
    labels = _tick_texts(axis, which)
    if labels is None:
        return 0.0, 0.0, 0.0
    fmt = axis.get_major_formatter()
    size = matplotlib.rcParams[f"{axis.axis_name}tick.labelsize"]
    boxes = [_text_box(axis.figure, renderer, s, fontsize=size) for _, s in labels]
    offset = fmt.get_offset() if hasattr(fmt, "get_offset") else ""
    _, off_h = _text_box(axis.figure, renderer, offset, fontsize=size)
    return max((b[0] for b in boxes), default=0.0), max((b[1] for b in boxes), default=0.0), off_h


def _decorations(ax, renderer) -> np.ndarray:
    """Inches taken by ``ax``'s ticks, labels, titles and legend: left, right, below, above.

    Computed from the texts' sizes and the rcParams' tick lengths and pads, not through
    ``ax.get_tightbbox``, which creates and measures every tick (see :func:`_tick_labels`).
    """
    rc = matplotlib.rcParams
    px = ax.figure.dpi / 72.0  # pixels per point
    yw, _, y_off = _tick_labels(ax.yaxis, renderer, "left")
    xw, xh, _ = _tick_labels(ax.xaxis, renderer, "bottom")
    left = (rc["ytick.major.size"] + (rc["ytick.major.pad"] if yw else 0.0)) * px + yw
    below = (rc["xtick.major.size"] + (rc["xtick.major.pad"] if xh else 0.0)) * px + xh
    if ax.yaxis.label.get_text():
        left += rc["axes.labelpad"] * px + ax.yaxis.label.get_window_extent(renderer).width
    if ax.xaxis.label.get_text():
        below += rc["axes.labelpad"] * px + ax.xaxis.label.get_window_extent(renderer).height
    titles = [t for t in (ax.title, ax._left_title, ax._right_title) if t.get_text()]
    above = max([t.get_window_extent(renderer).height for t in titles], default=0.0)
    above = max(above + rc["axes.titlepad"] * px if titles else 0.0, y_off + 2 * px)
    right = xw / 2  # the last x tick label reaches past the axes by half its width
    slanted = _slanted_xticks(ax, renderer)
    if slanted is not None:
        over_left, right, slanted_h = slanted
        left = max(left, over_left)
        below += slanted_h - xh
    legend = ax.get_legend()
    if legend is not None:
        right = max(right, legend.get_window_extent(renderer).x1 - ax.bbox.x1)
    return np.array([left, right, below, above]) / ax.figure.dpi


_RIGHT_LOCS = {1: "upper right", 4: "lower right", 5: "right", 7: "center right"}
"""Legend location codes that put a figure legend at the figure's right edge."""


def _legend_side(legend) -> str:
    """``"bottom"`` for a figure legend at the lower centre, ``"right"`` at the right edge.

    ``loc="outside right upper"`` (what a constrained layout makes room for) counts as
    ``"right"``, ``"outside lower center"`` as ``"bottom"``; other places are refused, as
    :func:`fixed_layout` would leave them over the axes.
    """
    outside = getattr(legend, "_outside_loc", None)
    if outside == "lower" or (outside is None and legend._loc == 8):
        return "bottom"
    if outside == "right" or (outside is None and legend._loc in _RIGHT_LOCS):
        return "right"
    raise ValueError(f"fixed_layout: a figure legend at loc {legend._loc} is not supported")


def fixed_layout(fig, axes, legend=None) -> None:
    """Place the grid ``axes`` by measured margins, instead of a layout engine.

    The figure's suptitle is moved to the top pad (centred). The figure ``legend`` gets a
    strip of its own: placed ``lower center``, one of its height at the bottom; placed at
    the right edge (``upper right``, ``outside right upper``, ``center right``...), one of its
    width at the right, and it is anchored to the axes' span there (its top level with the
    top axes' top for ``upper``), so it stays clear of a long suptitle. Every margin and gap
    between axes is their measured decorations (:func:`_decorations`) plus
    :data:`LAYOUT_PAD_IN`. Measured twice, at a first guess and at the positions that gave:
    the tick labels depend on the axes' lengths (more ticks on a taller axis). The
    measurement creates no tick artists and draws nothing (:func:`_decorations`; the
    second pass finds the texts' sizes in matplotlib's cache), where a constrained layout
    measures every axes twice through its ticks.
    """
    axes = np.atleast_2d(np.asarray(axes, dtype=object))
    nr, nc = axes.shape
    fig.set_dpi(DPI)  # measure at the output resolution
    w, h = fig.get_size_inches()
    pad = LAYOUT_PAD_IN
    renderer = fig.canvas.get_renderer()
    top0, bottom, edge = h - pad, 0.0, w
    if fig._suptitle is not None:
        fig._suptitle.set_y(1.0 - pad / h)  # va "top": its top line at the pad
        top0 = fig._suptitle.get_window_extent(renderer).y0 / fig.dpi
    side = None if legend is None else _legend_side(legend)
    if side == "bottom":
        bottom = legend.get_window_extent(renderer).y1 / fig.dpi
    elif side == "right":
        legend.borderaxespad = 0.0  # the pad is LAYOUT_PAD_IN, as for every other strip
        edge = w - pad - legend.get_window_extent(renderer).width / fig.dpi
    fig.subplots_adjust(left=0.1, right=0.97, bottom=(bottom + 0.5) / h, top=(top0 - 0.4) / h)
    for _ in range(2):
        deco = np.array([[_decorations(ax, renderer) for ax in row] for row in axes])
        left = pad + deco[:, 0, 0].max()
        right = edge - pad - deco[:, -1, 1].max()
        top = top0 - pad - deco[0, :, 3].max()
        low = bottom + pad + deco[-1, :, 2].max()
        hgap = max([(deco[i, :, 2] + deco[i + 1, :, 3]).max() + pad for i in range(nr - 1)] or [0])
        wgap = max([(deco[:, j, 1] + deco[:, j + 1, 0]).max() + pad for j in range(nc - 1)] or [0])
        # subplots_adjust's spaces are fractions of the mean axes height / width
        cell_h = (top - low - (nr - 1) * hgap) / nr
        cell_w = (right - left - (nc - 1) * wgap) / nc
        fig.subplots_adjust(
            left=left / w,
            right=right / w,
            bottom=low / h,
            top=top / h,
            hspace=hgap / cell_h,
            wspace=wgap / cell_w,
        )
    if side == "right":
        legend.set_bbox_to_anchor(
            (edge / w, low / h, (w - pad - edge) / w, (top - low) / h), fig.transFigure
        )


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
    kind; the list is empty without a scenario (the robustness configs).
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
