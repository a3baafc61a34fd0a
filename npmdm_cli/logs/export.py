"""A simulated run's trace (``npmdm run --save-traces``: ``traces/<key>.npz``) as a CSV log.

The CSV has the layout :func:`npmdm_cli.logs.reader.read_log` reads, so the simulator's
output can stand in for a test-bench log: ``t`` and every one-dimensional signal of the
trace (``r, y, x1, x2, v_hat, u, u_n, u_ad, u_dob, e, ...``, see
``npmdm_cli.engine.codes.TRACE_COLUMNS``). Position columns (``r``, ``y``, ``x1``, ``e``)
can be written in um or nm, as a bench export might be.
"""

from __future__ import annotations

import zipfile
import zlib
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.logs.reader import UNITS, LogError
from npmdm_cli.util.npz import NpzError, load_npz

__all__ = ["SCALED_COLUMNS", "export_trace"]

SCALED_COLUMNS = ("r", "y", "x1", "e", "x_m1")
"""Trace columns written in the chosen position unit."""


def export_trace(trace: str | Path, out: str | Path, unit: str = "m") -> Path:
    """Write the 1-D signals of a trace ``.npz`` as CSV.

    Parameters
    ----------
    trace : str or pathlib.Path
        A ``traces/<run_key>.npz`` written by ``npmdm run --save-traces``.
    out : str or pathlib.Path
        The CSV to write (parent directories are created).
    unit : {"m", "um", "nm"}
        Unit of the position columns :data:`SCALED_COLUMNS`.

    Returns
    -------
    pathlib.Path
        ``out``.

    Raises
    ------
    LogError
        If the file is not a readable trace with a ``t`` column, or the unit is unknown.
    """
    trace, out = Path(trace), Path(out)
    if unit not in UNITS:
        raise LogError(f"--unit {unit!r}: choose one of {', '.join(UNITS)}")
    try:
        data = load_npz(trace)
    except NpzError as exc:
        raise LogError(str(exc)) from None
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        raise LogError(f"{trace}: not a trace file (.npz): {' '.join(str(exc).split())}") from None
    if "t" not in data:
        raise LogError(f"{trace}: no 't' in the trace (is it an npmdm trace?)")
    n = len(data["t"])
    cols = {
        k: (v / UNITS[unit] if k in SCALED_COLUMNS else v)
        for k, v in data.items()
        if v.ndim == 1 and len(v) == n and np.issubdtype(v.dtype, np.number)
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(cols).to_csv(out, index=False, float_format="%.17g")
    return out
