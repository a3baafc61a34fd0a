"""Human labels of swept keys for table headers: ``reference.frequency_hz`` -> "frequency (Hz)".

Tables print the swept values as ``runs.csv`` holds them, in SI units, so the label names
the quantity (the key's last part without its unit suffix) and that unit, in parentheses as
the thesis's tables ("RMSE (nm)") and every figure axis of the report have it. A key without a
known unit suffix keeps its section for context (``dob.kind`` -> "dob kind"). Plot axes,
which rescale the values (m to mm or µm), are :func:`npmdm_cli.report.axes.axis_quantity`.
"""

from __future__ import annotations

__all__ = ["UNIT_SUFFIXES", "key_label", "row_header"]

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
    name = key.rsplit(".", 1)[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return f"{name[: -len(suffix)].replace('_', ' ')} ({unit})"
    return key.replace(".", " ")


def row_header(row_key: str) -> str:
    """The index header of a thesis-layout table whose rows vary ``row_key``.

    The row labels are printed as in the thesis, each with its unit ("100 nm", "1 mm"), so
    the header names the quantity; rows that are controllers get "controller".

    Examples
    --------
    >>> row_header("reference.amplitude_m")
    'amplitude'
    >>> row_header("")
    'controller'
    """
    if not row_key:
        return "controller"
    return key_label(row_key).split(" (", 1)[0]
