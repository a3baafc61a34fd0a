"""Reading measured traces: a CSV log from the test bench into SI arrays on a uniform grid.

A log has one column per signal and one row per sample. The canonical names are ``t``
(time, s), ``r`` (reference), ``y`` (measured position; ``x`` is accepted for it), ``u``
(control output) and the optional parts ``u_ad``, ``u_dob``. Exports from ControlDesk or
other dSPACE tools name them otherwise; ``--map y=ypos,t=time`` maps canonical names to
the file's. Position columns (``r``, ``y``, ``x``) may be in m, um or nm (``--unit``).

What is refused, each with one line naming the file (:class:`LogError`, exit 2): a file
that cannot be read, a missing column (with the columns the file has), a non-numeric or
missing (NaN, empty) value, a time column that does not increase, and a non-uniform time
step (jitter above :data:`UNIFORM_RTOL` of the median step), unless ``resample`` is asked
for: then every column is linearly interpolated onto ``t0 + k * median(dt)``. Non-uniform
logs are not silently accepted because the metrics' spectra and the velocity estimates
assume one sample time. Bounded whatever the input: a path that is not a regular file (a
FIFO would block), a file over :data:`MAX_LOG_BYTES`, and a resampled grid of more than
:data:`MAX_RESAMPLE_FACTOR` times the log's samples or :data:`MAX_RESAMPLED` samples are
refused the same way.
"""

from __future__ import annotations

import difflib
import stat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.config.errors import ConfigError

__all__ = ["POSITION_COLUMNS", "UNITS", "UNIFORM_RTOL", "Log", "LogError", "parse_map", "read_log"]

UNITS = {"m": 1.0, "um": 1e-6, "nm": 1e-9}
"""Position units accepted by ``--unit`` and their factor to metres."""
POSITION_COLUMNS = ("r", "y", "x", "e")
"""Canonical columns that hold positions or position errors (scaled by the unit)."""
UNIFORM_RTOL = 0.01
"""Largest ``|dt - median(dt)| / median(dt)`` of a log read as uniformly sampled."""
ALIASES = {"y": ("x",)}
"""A canonical column may be found under these names when it is absent."""
MAX_LOG_BYTES = 512 << 20
"""The largest log file read [bytes]: pandas needs a few times the file's size."""
MAX_RESAMPLE_FACTOR = 4
"""The resampled grid holds at most this many times the log's samples (more is invented)."""
MAX_RESAMPLED = 40_000_000
"""The most samples of a resampled grid: an hour at 10 kHz, with margin (0.3 GB a column)."""


class LogError(ConfigError):
    """A problem with a measured log: one line, exit code 2, no traceback."""


@dataclass
class Log:
    """A log in SI units on a uniform grid.

    Attributes
    ----------
    path : pathlib.Path
        The file read.
    t : numpy.ndarray
        Sample times [s], uniform.
    signals : dict[str, numpy.ndarray]
        Canonical name -> values (positions in m).
    sample_time_s : float
        The uniform step.
    resampled : bool
        True if the file's time column was not uniform and was interpolated.
    """

    path: Path
    t: np.ndarray
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    sample_time_s: float = 0.0
    resampled: bool = False

    def get(self, name: str) -> np.ndarray | None:
        """Signal ``name`` or None if the log has none."""
        return self.signals.get(name)


def parse_map(items: list[str] | None) -> dict[str, str]:
    """``["y=ypos,t=time", "u=ctrl"]`` -> ``{"y": "ypos", "t": "time", "u": "ctrl"}``."""
    out: dict[str, str] = {}
    for item in items or []:
        for part in item.split(","):
            if not part.strip():
                continue
            name, sep, column = part.partition("=")
            if not sep or not name.strip() or not column.strip():
                raise LogError(f"--map {part!r}: expected NAME=COLUMN, e.g. y=ypos")
            out[name.strip()] = column.strip()
    return out


def _delimiter(path: Path) -> str:
    """Comma, semicolon or tab: whichever the header line (first non-# line) holds most."""
    with path.open(encoding="utf-8", errors="replace") as fh:
        for line in fh:
            if line.strip() and not line.lstrip().startswith("#"):
                return max((",", ";", "\t"), key=line.count)
    return ","


def _frame(path: Path) -> pd.DataFrame:
    try:
        st = path.stat()
    except FileNotFoundError:
        raise LogError(f"{path}: no such file") from None
    except OSError as exc:
        raise LogError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        what = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise LogError(f"{path}: {what}; a log is a CSV file")
    if st.st_size > MAX_LOG_BYTES:
        raise LogError(
            f"{path}: {st.st_size / 2**20:.0f} MiB, over the {MAX_LOG_BYTES >> 20} MiB a log may "
            "have (cut it into windows)"
        )
    try:
        frame = pd.read_csv(path, sep=_delimiter(path), comment="#", skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, OSError) as e:
        raise LogError(f"{path}: cannot read as CSV: {' '.join(str(e).split())}") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    if len(frame) < 3:
        raise LogError(f"{path}: {len(frame)} data rows; a log needs at least 3")
    return frame


def _column_name(path: Path, frame: pd.DataFrame, name: str, mapping: dict[str, str]) -> str | None:
    have = list(frame.columns)
    if name in mapping:
        col = mapping[name]
        if col not in have:
            hint = difflib.get_close_matches(col, have, n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else f" (columns: {', '.join(have)})"
            raise LogError(f"{path}: --map {name}={col}: no column {col!r}{extra}")
        return col
    for candidate in (name, *ALIASES.get(name, ())):
        if candidate in have:
            return candidate
    return None


def _numeric(path: Path, frame: pd.DataFrame, col: str, name: str) -> np.ndarray:
    values = pd.to_numeric(frame[col], errors="coerce")
    bad = values.isna() & frame[col].notna()
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise LogError(
            f"{path}: column {col!r}: non-numeric value {frame[col].iloc[row]!r} at data row "
            f"{row + 1}"
        )
    arr = values.to_numpy(dtype=float)
    nan = ~np.isfinite(arr)
    if nan.any():
        raise LogError(
            f"{path}: column {col!r}: {int(nan.sum())} missing/NaN/inf value(s) (first at data "
            f"row {int(np.flatnonzero(nan)[0]) + 1}); the log must be complete"
        )
    return arr


#: Largest position a log may hold [m]. Far beyond any stage, and far below where the
#: error in nm squared (Eq. 35) overflows: a larger value would give an infinite RMSE beside
#: NaN spectra, so it is refused instead.
POSITION_LIMIT_M = 1.0e3


def _bounded_position(path: Path, col: str, values: np.ndarray) -> None:
    big = np.abs(values) > POSITION_LIMIT_M
    if big.any():
        row = int(np.flatnonzero(big)[0])
        raise LogError(
            f"{path}: column {col!r}: position {values[row]:.3g} m at data row {row + 1} is "
            f"beyond {POSITION_LIMIT_M:g} m (wrong --unit?)"
        )


def _uniform(path: Path, t: np.ndarray, resample: bool) -> tuple[np.ndarray | None, float]:
    """The uniform grid to interpolate onto (None if ``t`` is uniform) and the step."""
    dt = np.diff(t)
    if np.any(dt <= 0):
        row = int(np.flatnonzero(dt <= 0)[0]) + 2
        raise LogError(f"{path}: column 't': time does not increase at data row {row}")
    ts = float(np.median(dt))
    jitter = float(np.max(np.abs(dt - ts)) / ts)
    if jitter <= UNIFORM_RTOL:
        return None, ts
    if not resample:
        raise LogError(
            f"{path}: column 't': non-uniform sample time (step {dt.min():.3g}-{dt.max():.3g} s, "
            f"median {ts:.3g} s); pass --resample to interpolate onto a uniform grid"
        )
    n = np.floor((t[-1] - t[0]) / ts + 1e-9) + 1
    cap = min(MAX_RESAMPLED, MAX_RESAMPLE_FACTOR * len(t))
    if not n <= cap:
        raise LogError(
            f"{path}: column 't': --resample at the median step {ts:.3g} s would make {n:.3g} "
            f"samples from {len(t)}, over the limit {cap} (min({MAX_RESAMPLE_FACTOR} x the "
            f"log's samples, {MAX_RESAMPLED})): the time column has gaps or outliers"
        )
    return t[0] + ts * np.arange(int(n)), ts


def read_log(
    path: str | Path,
    required: tuple[str, ...],
    optional: tuple[str, ...] = (),
    mapping: dict[str, str] | None = None,
    unit: str = "m",
    resample: bool = False,
) -> Log:
    """Read a CSV log into SI units on a uniform time grid.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file (delimiter sniffed: comma, semicolon or tab; ``#`` lines skipped).
    required, optional : tuple of str
        Canonical signal names (besides ``t``, which is always required).
    mapping : dict, optional
        Canonical name -> column name in the file (``--map``).
    unit : {"m", "um", "nm"}
        Unit of the position columns ``r``, ``y`` (``x``).
    resample : bool
        Interpolate a non-uniform log onto a uniform grid instead of refusing it.

    Returns
    -------
    Log

    Raises
    ------
    LogError
        One line naming the file and the problem (see the module docstring).
    """
    path = Path(path)
    mapping = dict(mapping or {})
    if unit not in UNITS:
        raise LogError(f"--unit {unit!r}: choose one of {', '.join(UNITS)}")
    unknown = sorted(set(mapping) - {"t", *required, *optional})
    if unknown:
        raise LogError(
            f"--map {unknown[0]}=...: {unknown[0]!r} is not a signal of this command "
            f"(signals: {', '.join(('t', *required, *optional))})"
        )
    frame = _frame(path)
    signals: dict[str, np.ndarray] = {}
    for name in ("t", *required, *optional):
        col = _column_name(path, frame, name, mapping)
        if col is None:
            if name in optional:
                continue
            hint = difflib.get_close_matches(name, list(frame.columns), n=1, cutoff=0.5)
            tip = (
                f"did you mean --map {name}={hint[0]}?"
                if hint
                else f"map one with --map {name}=COLUMN"
            )
            raise LogError(
                f"{path}: missing column {name!r} (columns: {', '.join(frame.columns)}); {tip}"
            )
        values = _numeric(path, frame, col, name)
        signals[name] = values * UNITS[unit] if name in POSITION_COLUMNS else values
        if name in POSITION_COLUMNS:
            _bounded_position(path, col, signals[name])
    t = signals.pop("t")
    grid, ts = _uniform(path, t, resample)
    if grid is not None:
        signals = {k: np.interp(grid, t, v) for k, v in signals.items()}
        t = grid
    return Log(path=path, t=t, signals=signals, sample_time_s=ts, resampled=grid is not None)
