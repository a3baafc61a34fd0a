"""A simulated run's trace (``npmdm run --save-traces``: ``traces/<key>.npz``) as a CSV log.

The CSV has the layout :func:`npmdm_cli.logs.reader.read_log` reads, so the simulator's
output can stand in for a test-bench log: ``t`` and every one-dimensional signal of the
trace (``r, y, x1, x2, v_hat, u, u_n, u_ad, u_dob, e, ...``, see
``npmdm_cli.engine.codes.TRACE_COLUMNS``). Position columns (``r``, ``y``, ``x1``, ``e``)
can be written in um or nm, as a bench export might be.

The run's metric window and the trace's decimation, which the trace keeps as scalars
(``window_start_s``, ``window_end_s``, ``trace_every``), head the CSV as ``# npmdm KEY:
VALUE`` lines (JSON values; the reader skips ``#`` lines): ``# npmdm window_s: [1.0,
null]``, ``# npmdm trace_every: 10`` and, for a trace of an ``npmdm run`` folder, ``# npmdm
source: {"experiment": ..., "controller": ..., "run_key": ...}``. :func:`trace_header` reads them back, so that
``npmdm metrics`` evaluates the exported trace over the run's window.
"""

from __future__ import annotations

import json
import math
import zipfile
import zlib
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.logs.reader import UNITS, LogError
from npmdm_cli.util.npz import NpzError, load_npz

__all__ = ["HEADER_PREFIX", "SCALED_COLUMNS", "export_trace", "trace_header", "trace_source"]

SCALED_COLUMNS = ("r", "y", "x1", "e", "x_m1")
"""Trace columns written in the chosen position unit."""

MAX_SOURCE_BYTES = 64 << 20
"""Largest manifest.json or runs.csv read to name a trace's run (:func:`trace_source`)."""

HEADER_PREFIX = "# npmdm "
"""The start of a header line holding a trace setting."""


def trace_source(trace: Path) -> dict | None:
    """``{"experiment", "controller", "run_key"}`` of a trace under an ``npmdm run`` folder
    (``<results>/traces/<run_key>.npz``, its manifest and runs.csv beside), else None."""
    results = trace.parent.parent
    files = (results / "manifest.json", results / "runs.csv")
    try:  # regular files of a sane size only: a FIFO or a huge file in their place is not read
        if not all(f.is_file() and f.stat().st_size <= MAX_SOURCE_BYTES for f in files):
            return None
        manifest = json.loads((results / "manifest.json").read_text(encoding="utf-8"))
        runs = pd.read_csv(results / "runs.csv", usecols=["run_key", "controller"], dtype=str)
    except (OSError, ValueError, KeyError):
        return None
    match = runs.loc[runs["run_key"] == trace.stem, "controller"]
    if not isinstance(manifest, dict) or match.empty:
        return None
    return {
        "experiment": str(manifest.get("experiment", results.name)),
        "controller": str(match.iloc[0]),
        "run_key": trace.stem,
    }


def _header_lines(data: dict[str, np.ndarray], source: dict | None = None) -> list[str]:
    """``# npmdm window_s: [t0, t1]``, ``# npmdm trace_every: N`` of a trace's scalars and
    ``# npmdm source: {...}`` (:func:`trace_source`)."""

    def scalar(name: str) -> float | None:  # a malformed setting is left out, never fatal
        v = data.get(name)
        if v is None or v.size != 1 or not np.issubdtype(v.dtype, np.number):
            return None
        return float(v.ravel()[0])

    lines = []
    start, end, every = scalar("window_start_s"), scalar("window_end_s"), scalar("trace_every")
    if start is not None and math.isfinite(start):
        window = [start, None if end is None or not math.isfinite(end) else end]
        lines.append(f"{HEADER_PREFIX}window_s: {json.dumps(window)}")
    if every is not None and math.isfinite(every) and every >= 1:
        lines.append(f"{HEADER_PREFIX}trace_every: {int(every)}")
    if source:
        lines.append(f"{HEADER_PREFIX}source: {json.dumps(source)}")
    return lines


def trace_header(path: str | Path, max_lines: int = 50) -> dict:
    """The ``# npmdm KEY: VALUE`` settings heading a CSV log (none: an empty dict).

    Only the comment lines before the header row are read; a value that is not JSON is
    skipped (a hand-written comment is no setting).

    Examples
    --------
    ``# npmdm window_s: [0.0, null]`` gives ``{"window_s": [0.0, None]}``.
    """
    out: dict = {}
    try:
        with Path(path).open(encoding="utf-8", errors="replace") as fh:
            for _, line in zip(range(max_lines), fh, strict=False):
                if not line.lstrip().startswith("#"):
                    break
                if not line.startswith(HEADER_PREFIX):
                    continue
                key, sep, value = line[len(HEADER_PREFIX) :].partition(":")
                if not sep:
                    continue
                try:
                    out[key.strip()] = json.loads(value)
                except ValueError:
                    continue
    except OSError:
        return {}
    return out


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
    with out.open("w", encoding="utf-8", newline="") as fh:
        fh.writelines(line + "\n" for line in _header_lines(data, trace_source(trace)))
        pd.DataFrame(cols).to_csv(fh, index=False, float_format="%.17g", lineterminator="\n")
    return out
