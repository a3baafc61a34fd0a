"""Human labels of swept keys for table headers: ``reference.frequency_hz`` -> "frequency (Hz)".

Tables print the swept values as ``runs.csv`` holds them, in SI units, so the label names
the quantity (the key's last part without its unit suffix) and that unit, in parentheses as
the thesis's tables ("RMSE (nm)") and every figure axis of the report have it. A key without a
known unit suffix keeps its section for context (``dob.kind`` -> "dob kind"). Plot axes,
which rescale the values (m to mm or µm), are :func:`npmdm_cli.report.axes.axis_quantity`.
"""

from __future__ import annotations

__all__ = [
    "UNIT_SUFFIXES",
    "column_name",
    "key_label",
    "metric_label",
    "printed_scale",
    "row_header",
    "scenario_label",
]

#: Field-name suffix -> unit, longest suffix first (the config's unit convention).
UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_N_s_per_m", "N s/m"),
    ("_N_per_m", "N/m"),
    ("_N_per_A", "N/A"),
    ("_m_per_s", "m/s"),
    ("_rad_s", "rad/s"),
    ("_m_s2", "m/s²"),
    ("_m_s3", "m/s³"),
    ("_m_s", "m/s"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
    ("_nm", "nm"),
    ("_m", "m"),
    ("_s", "s"),
    ("_N", "N"),
)


def key_label(key: str) -> str:
    """A dotted config key as a header: quantity and unit.

    Examples
    --------
    >>> key_label("reference.frequency_hz")
    'frequency (Hz)'
    >>> key_label("sensor.noise_std_m")
    'noise std (m)'
    >>> key_label("dob.kind")
    'dob kind'
    """
    if not key:
        return key
    quantity, unit = _key_unit(key)
    return f"{quantity} ({unit})" if unit else quantity


#: Metric column -> its label with unit, for table headers and captions.
_METRIC_LABELS: dict[str, str] = {
    "max_error_nm": "max error (nm)",
    "rmse_nm": "RMSE (nm)",
    "mean_error_nm": "mean error (nm)",
    "p95_abs_error_nm": "95th-percentile abs. error (nm)",
    "p99_abs_error_nm": "99th-percentile abs. error (nm)",
}

#: Scale of a printed number to its SI value -> SI prefix (1e-6: the label is in µ-units).
_PREFIXES: dict[float, str] = {1.0: "", 1e-3: "m", 1e-6: "µ", 1e-9: "n"}


def metric_label(metric: str) -> str:
    """A metric column as a header: ``"rmse_nm"`` -> ``"RMSE (nm)"``.

    Examples
    --------
    >>> metric_label("max_error_nm")
    'max error (nm)'
    >>> metric_label("saturation_fraction")
    'saturation fraction'
    """
    if metric in _METRIC_LABELS:
        return _METRIC_LABELS[metric]
    quantity, unit = _key_unit(metric)
    return quantity.replace("_", " ") + (f" ({unit})" if unit else "")


def _key_unit(key: str) -> tuple[str, str | None]:
    """``(quantity, SI unit)`` of a dotted key; unit None without a known suffix."""
    name = key.rsplit(".", 1)[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)].replace("_", " "), unit
    return key.replace(".", " "), None


def printed_scale(labels, values) -> float | None:
    """The scale from a thesis table's printed row labels to their SI values, or None.

    ``values / labels`` taken over the rows whose label is a plain number, when it is one
    power of 1000 for all of them (Table 4 prints 5e-8 m as "0.05": 1e-6, µm); None when
    the labels carry their own units ("100 nm") or do not agree.

    Examples
    --------
    >>> printed_scale(["0.05", "0.1"], [5e-8, 1e-7])
    1e-06
    >>> printed_scale(["100 nm", "1 mm"], [1e-7, 1e-3]) is None
    True
    """
    scales = set()
    for label, value in zip(labels, values, strict=False):
        try:
            shown, si = float(str(label)), float(value)
        except (TypeError, ValueError):
            return None
        if not (shown and si == si):
            continue
        ratio = si / shown
        near = [p for p in _PREFIXES if abs(ratio / p - 1) < 1e-6]
        if not near:
            return None
        scales.add(near[0])
    return scales.pop() if len(scales) == 1 else None


def row_header(row_key: str, scale: float | None = None) -> str:
    """The row header of a thesis-layout table whose rows vary ``row_key``, with its unit.

    ``scale`` is :func:`printed_scale` of the printed labels: with it the header names the
    unit the labels are printed in ("amplitude (µm)" for Table 4); without it the labels
    carry their units ("100 nm", "1 mm") and the header names the quantity. Rows that are
    controllers get "controller".

    Examples
    --------
    >>> row_header("reference.amplitude_m", 1e-6)
    'amplitude (µm)'
    >>> row_header("reference.v_max_m_s", 1e-3)
    'v max (mm/s)'
    >>> row_header("reference.amplitude_m")
    'amplitude'
    >>> row_header("")
    'controller'
    """
    if not row_key:
        return "controller"
    quantity, unit = _key_unit(row_key)
    if scale is None or unit is None:
        return quantity
    return f"{quantity} ({_PREFIXES[scale]}{unit})"


def column_name(header: str) -> str:
    """A header with its unit as a machine-readable CSV column name.

    Examples
    --------
    >>> column_name("amplitude (µm)")
    'amplitude_um'
    >>> column_name("v max (mm/s)")
    'v_max_mm_s'
    >>> column_name("controller")
    'controller'
    """
    text = header.replace("µ", "u").replace("/", " ").replace("(", " ").replace(")", " ")
    return "_".join(text.split())


def scenario_label(key: str, value) -> str:
    """A swept value as a person reads it: ``"frequency (Hz) = 0.5"``.

    Examples
    --------
    >>> scenario_label("reference.frequency_hz", 0.5)
    'frequency (Hz) = 0.5'
    """
    shown = f"{value:.6g}" if isinstance(value, float) else str(value)
    return f"{key_label(key)} = {shown}"
