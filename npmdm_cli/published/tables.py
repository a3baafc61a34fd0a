"""Published results of the thesis: every cell of Tables 2-9 and 13-19.

The cells are shipped in ``npmdm_cli/published/data/published.csv``, one row per printed
cell, with these columns:

``table``
    Table number in the thesis (int).
``metric``
    ``"max_error_nm"`` (maximum of ``|e(t)|``, ``e = r - x1``) or ``"rmse_nm"``.
``row_label``
    The row heading exactly as printed (``"0.05"``, ``"1 μm"``, ``"old MRAC"``, ...).
``row_key``
    Dotted config key the row varies (``reference.amplitude_m``,
    ``reference.frequency_hz``, ``reference.height_m``, ``reference.v_max_m_s``);
    empty when the rows are controllers and for the multi-step row.
``row_value``
    The row's value in SI units (m, Hz, m/s); NaN when ``row_key`` is empty.
``column_label``
    The column heading as printed (a controller, or ``"RMSE (nm)"`` /
    ``"Maximum error (nm)"`` in Tables 2, 3 and 13).
``controller``
    Our controller name for the cell (see the naming rule below).
``value``, ``unit``
    The printed number (float) and its unit (always ``"nm"``).
``note``
    Free text for oddities of the printed table (mostly empty).

Where the tables are
--------------------
==========  ===================================================================
Table       Location in the thesis
==========  ===================================================================
2           Section 4.1, simulation, sine reference (rows: controllers)
3           Section 4.2, simulation with sensor noise (rows: controllers)
4, 5        Section 5.1.1, machine, changing sine amplitude at 0.2 Hz
            (rows: amplitude in μm, 0.05 ... 5000)
6, 7        Section 5.1.2, machine, changing sine frequency, 100 nm amplitude
            (rows: frequency in Hz, 0.25 ... 2)
8, 9        Section 5.1.2, machine, changing sine frequency, 1 mm amplitude
            (rows: frequency in Hz; Table 9 prints the 0.5 Hz row before 0.25 Hz)
13          Appendix A.2, simulation of Section 4.3, unknown input matrix
            extensions (rows: "MRAC _{un}", "DFMRAC _{un}")
14, 15      Appendix A.3, machine, single sine tests of Section 5.1 at 0.1 Hz
            (rows: 100 nm, 1 μm, 1 mm, 4 mm; the captions repeat those of
            Tables 4 and 5)
16, 17      Appendix A.3, machine, step tests of Section 5.2 / 5.2.1 (rows:
            10 μm and 1 mm double steps, v_max 1 mm/s, and the multi-step
            reference of Figure 51)
18, 19      Appendix A.3, machine, 10 mm step at different maximum velocities,
            Section 5.2.2 / Figure 55 (rows: velocity in mm/s, 1 ... 5)
==========  ===================================================================

Metrics: Tables 4, 6, 8, 14, 16, 18 are maximum error; Tables 5, 7, 9, 15, 17,
19 are RMSE; Tables 2, 3 and 13 hold both (one column each).

Controller naming rule
----------------------
Printed names map to ``pi_sfc`` ("PI-SFC"), ``new_mrac`` ("new MRAC"),
``mrac_un`` ("MRAC un"), ``dfmrac`` ("DFMRAC") and ``dfmrac_un`` ("DFMRAC un").
"old MRAC" depends on the chapter:

* Chapter 4 and Appendix A.2 (Tables 2, 3, 13) are simulations; their old MRAC
  is the thesis's simulated one with ``beta(x) = [x1, x2, 1]`` -> ``old_mrac``.
* Chapter 5 and Appendix A.3 (Tables 4-9, 14-19) are experiments on the NPMDM,
  which ran the old MRAC previously implemented on the machine with
  ``beta(x) = [1, x1, x2]`` (Section 5.1, text at Figure 30; Table 12 lists its
  gain as Gamma_old,2) -> ``old_mrac_machine``.
"""

from __future__ import annotations

from importlib import resources
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas


__all__ = ["CONTROLLERS", "DATA_PATH", "METRICS", "TABLES", "load_published", "table"]

#: Location of the CSV inside the installed package (a :class:`importlib.resources` traversable).
DATA_PATH = resources.files("npmdm_cli.published") / "data" / "published.csv"

#: Controller names that may appear in the ``controller`` column.
CONTROLLERS = (
    "pi_sfc",
    "old_mrac",
    "old_mrac_machine",
    "new_mrac",
    "mrac_un",
    "dfmrac",
    "dfmrac_un",
)

#: Metric names that may appear in the ``metric`` column.
METRICS = ("max_error_nm", "rmse_nm")

#: Captions of the transcribed tables, as printed.
TABLES: dict[int, str] = {
    2: "RMSE and maximum error of the sine simulation.",
    3: "RMSE and maximum error of the noise case simulation.",
    4: "Maximum error values in nm of the changing sine amplitude test.",
    5: "RMSE values in nm of the changing sine amplitude test.",
    6: "Maximum error values of the sine reference test with different frequencies "
    "and a fixed 100 nm amplitude.",
    7: "RMSE values of the sine reference test with different frequencies and a "
    "fixed 100 nm amplitude.",
    8: "Maximum error values of the sine reference test with different frequencies "
    "and a fixed 1 mm amplitude.",
    9: "RMSE values of the sine reference test with different frequencies and a fixed 1 mm amplitude.",
    13: "RMSE and maximum error for the extensions to the unknown input matrix.",
    14: "Maximum error values in nm of the changing sine amplitude test.",
    15: "RMSE values in nm of the changing sine amplitude test.",
    16: "Maximum error values in nm from step experiment.",
    17: "RMSE values in nm from step experiment.",
    18: "Maximum error in nm when testing a step reference at different velocities.",
    19: "RMSE in nm when testing a step reference at different velocities.",
}

_STR_COLUMNS = ("metric", "row_label", "row_key", "column_label", "controller", "unit", "note")


def load_published() -> pd.DataFrame:
    """Load every published cell.

    Returns
    -------
    pandas.DataFrame
        One row per printed cell, in the printed order (table by table, row by
        row, column by column). ``table`` is ``int64``, ``row_value`` and
        ``value`` are ``float64`` (``row_value`` is NaN where the row has no
        numeric value); the text columns are ``str`` with ``""`` for empty.
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    with DATA_PATH.open("r", encoding="utf-8") as fh:
        df = pd.read_csv(
            fh,
            dtype={c: str for c in _STR_COLUMNS},
            keep_default_na=False,
        )
    df["table"] = df["table"].astype("int64")
    df["row_value"] = df["row_value"].where(df["row_value"] != "", "nan").astype("float64")
    df["value"] = df["value"].astype("float64")
    return df


def table(n: int, metric: str | None = None) -> pd.DataFrame:
    """Cells of one table.

    Parameters
    ----------
    n : int
        Table number (one of :data:`TABLES`).
    metric : str, optional
        ``"max_error_nm"`` or ``"rmse_nm"``; ``None`` keeps both.

    Returns
    -------
    pandas.DataFrame
        The matching rows of :func:`load_published`, in printed order, with a
        fresh ``RangeIndex``.

    Raises
    ------
    KeyError
        If ``n`` is not a transcribed table.
    ValueError
        If ``metric`` is not a known metric.
    """
    if n not in TABLES:
        raise KeyError(f"table {n} is not transcribed; available: {sorted(TABLES)}")
    if metric is not None and metric not in METRICS:
        raise ValueError(f"unknown metric {metric!r}; expected one of {METRICS}")
    df = load_published()
    mask = df["table"] == n
    if metric is not None:
        mask &= df["metric"] == metric
    return df[mask].reset_index(drop=True)
