"""Axis quantities and log-scale decade ticks shared by the report's figures.

:func:`axis_quantity` names a swept key's axis and its display unit, :func:`log_axis`
decides a log scale (values spanning more than :data:`LOG_SPAN`) and :func:`decade_ticks`
labels its decades plainly.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np

__all__ = ["LOG_SPAN", "axis_quantity", "decade_ticks", "log_axis"]

LOG_SPAN = 20.0
"""Swept values spanning more than this factor are drawn on log axes."""
_DISPLAY_UNITS = {  # suffix -> (unit, scale) candidates, longest suffix first
    "_rad_s": (("rad/s", 1.0),),
    "_m_s2": (("m/s²", 1.0),),
    "_m_s3": (("m/s³", 1.0),),
    "_m_s": (("mm/s", 1e3),),
    "_nm": (("nm", 1.0),),
    "_m": (("mm", 1e3), ("µm", 1e6)),
    "_hz": (("Hz", 1.0),),
    "_s": (("s", 1.0),),
}


def axis_quantity(key: str, values: Sequence[float] = ()) -> tuple[str, float]:
    """Axis label and scale of a swept key: ``"reference.amplitude_m"`` -> ("amplitude (µm)", 1e6).

    Metres are shown in mm when every value is at least 0.1 mm, else in µm; m/s in mm/s.
    Unknown suffixes keep the key and a scale of 1.
    """
    name = key.rsplit(".", 1)[-1]
    for suffix, choices in _DISPLAY_UNITS.items():
        if name.endswith(suffix):
            quantity = name[: -len(suffix)].replace("_", " ") or name
            unit, scale = choices[0]
            x = np.asarray([v for v in values if isinstance(v, int | float)], dtype=float)
            if len(choices) > 1 and x.size and np.nanmin(np.abs(x)) < 1e-4:
                unit, scale = choices[1]
            return f"{quantity} ({unit})", scale
    return key, 1.0


def _scaled(values, scale: float):
    """Numeric swept values times ``scale``; others (``dob.kind: snr``) as they are."""
    try:
        return np.asarray(values, dtype=float) * scale
    except (TypeError, ValueError):
        return np.asarray(values, dtype=str)


def log_axis(values) -> bool:
    """True for positive values spanning more than :data:`LOG_SPAN`."""
    try:
        x = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return False
    x = x[np.isfinite(x)]
    return x.size > 0 and bool(np.all(x > 0)) and x.max() / x.min() > LOG_SPAN


def _power(v: float) -> str:
    exp = math.floor(math.log10(v) + 1e-9)
    sup = str(exp).translate(str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"))
    mant = v / 10.0**exp
    return f"10{sup}" if abs(mant - 1) < 1e-9 else f"{mant:g}·10{sup}"


_VIEW_RTOL = 1e-6
"""Relative slack at the view's ends: wider than the one matplotlib draws a tick within."""


@functools.cache
def _in_view_log_locator_class():
    from matplotlib.ticker import LogLocator  # matplotlib only when a figure is drawn

    class InViewLogLocator(LogLocator):
        """A LogLocator returning only the locations inside its axis's view."""

        def __call__(self):
            locs = np.asarray(super().__call__())
            if self.axis is None:
                return locs
            lo, hi = sorted(self.axis.get_view_interval())
            return locs[(locs >= lo * (1 - _VIEW_RTOL)) & (locs <= hi * (1 + _VIEW_RTOL))]

    return InViewLogLocator


def _in_view_log_locator(base: float, subs):
    """A ``LogLocator(base, subs)`` returning only the locations inside its axis's view.

    An Axis creates a Tick (two marker lines, a grid line, two texts) for every location
    its locators return and then draws only those in view; a LogLocator returns the whole
    decades around the view, so about a third of the log axes' ticks of errors.png and
    published.png were created and never drawn. The drawn ticks are the same.
    """
    return _in_view_log_locator_class()(base, subs)


def decade_ticks(axis, lo: float, hi: float) -> None:
    """Decade ticks labelled plainly (0.1, 1, 10) or, on axes reaching below 10⁻³ or above
    10⁴, all as powers of ten (10⁻⁶, 10⁻⁴); at 1, 2 and 5 when the data span under two
    decades; no minor labels ("9×10⁰"). The locators give only the ticks in view
    (:func:`_in_view_log_locator`); the minor ones are the log scale's default ("auto")."""
    from matplotlib.ticker import FuncFormatter, NullFormatter  # late: only when a figure is drawn

    few = hi / lo < 100 if lo > 0 and np.isfinite(hi / lo) else False
    powers = lo > 0 and (lo < 1e-3 or hi > 1e4)

    def label(v: float, _pos=None) -> str:
        if v <= 0 or not np.isfinite(v):
            return ""
        return _power(v) if powers else f"{v:.10g}"

    axis.set_major_locator(_in_view_log_locator(10, (1.0, 2.0, 5.0) if few else (1.0,)))
    axis.set_major_formatter(FuncFormatter(label))
    axis.set_minor_locator(_in_view_log_locator(10, "auto"))
    axis.set_minor_formatter(NullFormatter())
