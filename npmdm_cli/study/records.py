"""Per-run records on disk: atomic writes, verification before reuse, runs.csv.

Layout of an experiment's results directory::

    runs/<run_key>.json    one record per finished run (temporary file, then os.replace)
    traces/<run_key>.npz   signals, with --save-traces
    runs.csv               rebuilt from verified records of the current matrix, never appended
    .runs.csv.stamp.json   the digest of the records runs.csv was built from (see below)
    manifest.json          provenance

A record is reused only if it is a regular file of at most :data:`MAX_RECORD_BYTES`, parses
to a mapping that matches :data:`RecordModel` (the required fields and their types), carries
its own ``run_key`` equal to its file name, the content hash of its run's scenario and
controller (:func:`scenario_hash`) and the SHA-256 of its own contents (:func:`record_digest`:
a hand-edited metric fails it), and, if it failed, failed in the simulation itself (an I/O
error is never a result). Anything else is recomputed, with one warning line naming the file.

An OSError while writing a record, runs.csv or any other result file is a
:class:`StorageError`: one line naming the path and the cause, never a failed run.

runs.csv is a function of the matrix's record keys in order, the records' contents and
the code that writes it (:func:`build_frame`, pandas): :func:`write_runs_csv` keeps the
SHA-256 of these and of the file it wrote in ``.runs.csv.stamp.json``, and leaves a
runs.csv that still matches both alone (it neither builds the frame nor imports pandas).
"""

from __future__ import annotations

import builtins
import contextlib
import errno
import functools
import hashlib
import json
import os
import stat
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, StrictFloat, StrictInt, StrictStr, ValidationError

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.config.schema import canonical
from npmdm_cli.fingerprint import library_version, source_hash
from npmdm_cli.study.matrix import Run
from npmdm_cli.util.memo import Memo, per_object

if TYPE_CHECKING:
    import pandas as pd


class OutputDirError(ValueError):
    """The results folder cannot be created or written (a usage error)."""


class StorageError(OutputDirError):
    """A result file cannot be written (disk full, read-only, a folder in the way).

    The message names the path and the cause. ``exit_code`` is 2, or 1 once the caller
    knows that finished runs are kept (:func:`npmdm_cli.study.runner.run_records`).
    """

    def __init__(self, message: str, exit_code: int = 2) -> None:
        super().__init__(message)
        self.exit_code = exit_code

    def __reduce__(self):  # across a process pool or Dask: message and code both
        return (type(self), (str(self), self.exit_code))


def storage_error(path: str | Path, exc: OSError) -> StorageError:
    """The :class:`StorageError` of ``exc`` raised while writing ``path``."""
    if isinstance(exc, StorageError):
        return exc
    cause = exc.strerror or str(exc) or type(exc).__name__
    code = f" ({errno.errorcode[exc.errno]})" if exc.errno in errno.errorcode else ""
    return StorageError(f"cannot write {path or 'a result file'}: {cause}{code}")


#: Errors of the disk, not of the program: reported as one line even without a path.
ENVIRONMENT_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EIO, errno.EFBIG})


#: Exception names of OSError and its subclasses: a failed record whose reason starts with
#: one of them failed on I/O, not in the simulation, and is recomputed.
IO_ERRORS = frozenset(
    name
    for name, obj in vars(builtins).items()
    if isinstance(obj, type) and issubclass(obj, OSError)
) | {"StorageError", "UnsupportedOperation"}

#: The largest record file read [bytes]: a record is ~2 KB; a scenario's recovery
#: columns add a few hundred bytes per event.
MAX_RECORD_BYTES = 1 << 20


@functools.cache
def file_mode() -> int:
    """The mode an ordinary ``open(path, "w")`` would give: ``0o666`` less the umask."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write_text(path: Path, text: str, durable: bool = True) -> None:
    """Write ``text`` to ``path`` via a temporary file in the same folder and os.replace.

    The file gets the umask's mode (``tempfile.mkstemp`` alone would make it 0600).
    ``durable`` flushes it to the disk (fsync) before the rename, against an OS crash; a
    killed process (even ``kill -9``) loses nothing either way, the page cache survives it.
    An OSError raises :class:`StorageError` naming ``path``; the temporary file is removed.
    """
    try:
        try:  # the folder is there but for the first record: no mkdir call per record
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        except FileNotFoundError:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise storage_error(path, exc) from None
    try:
        os.fchmod(fd, file_mode())
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            if durable:
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise storage_error(path, exc) from None
        raise


def check_out_dir(out_dir: Path) -> None:
    """Create ``out_dir`` and prove it writable, or raise :class:`OutputDirError`."""
    if str(out_dir) == "":
        raise OutputDirError("--out: empty path")
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputDirError(f"--out {out_dir}: a file is in the way (not a folder)")
    try:
        (out_dir / "runs").mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out_dir / "runs", prefix=".probe.", suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except FileExistsError:
        raise OutputDirError(f"--out {out_dir}: a file is in the way") from None
    except NotADirectoryError:
        raise OutputDirError(f"--out {out_dir}: a parent is a file, not a folder") from None
    except PermissionError:
        raise OutputDirError(f"--out {out_dir}: not writable (permission denied)") from None
    except OSError as exc:
        raise OutputDirError(f"--out {out_dir}: {exc.strerror or exc}") from None


def scenario_hash(run_: Run) -> str:
    """Content hash of everything a run computes from: its resolved scenario and controller.

    ``content_hash({"scenario": ..., "controller": ...})``, built from the two parts'
    canonical JSON (sorted keys, no spaces: the whole is the parts joined), the scenario's
    made once for all its controllers (:func:`_scenario_json`).
    """
    ctrl = canonical(run_.ctrl.model_dump(mode="json"))
    text = '{"controller":' + ctrl + ',"scenario":' + _scenario_json(run_.scenario) + "}"
    return hashlib.sha256(text.encode()).hexdigest()


#: The last few scenarios' JSON made by :func:`_scenario_json` (:func:`per_object`).
_SCENARIO_JSON: Memo[tuple[Any, str]] = Memo(8)


def _scenario_json(scenario: Any) -> str:
    """Canonical JSON of the scenario without the fields no number depends on.

    The controllers of a scenario are runs of the same (immutable) scenario object: its
    dump and JSON, ~0.2 ms, are made once for all of them.
    """
    return per_object(
        _SCENARIO_JSON,
        scenario,
        lambda s: canonical(s.model_dump(mode="json", exclude=_NOT_COMPUTED_FROM)),
    )


#: Fields a run's numbers do not depend on (the run key leaves them out too).
_NOT_COMPUTED_FROM = {"sweep", "controllers", "name", "description", "table", "traces"}


Number = StrictFloat | StrictInt | None


class _RecordBase(BaseModel):
    """The fields every record must carry, with their types; others are kept as they are."""

    model_config = ConfigDict(extra="allow", strict=True)

    run_key: StrictStr
    controller: StrictStr
    preset: StrictStr
    status: Literal["ok", "failed"]
    reason: StrictStr
    noise_seed: StrictStr
    scenario_hash: StrictStr


#: A record's schema: the fields of :class:`_RecordBase` and one number per metric.
RecordModel: type[BaseModel] = type(
    "RecordModel",
    (_RecordBase,),
    {"__annotations__": {m: Number for m in METRIC_COLUMNS}},
)


def record_path(records_dir: str | Path, key: str) -> Path:
    return Path(records_dir) / f"{key}.json"


def record_digest(rec: dict[str, Any]) -> str:
    """SHA-256 of a record's JSON contents without its ``digest`` field (sorted keys)."""
    body = {k: v for k, v in rec.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def write_record(records_dir: str | Path, key: str, row: dict[str, Any]) -> None:
    """A finished run's record, written atomically: ``runs/<key>.json``.

    ``row`` gains its ``digest`` (:func:`record_digest` of the record as JSON reads it back:
    numpy numbers become floats first). Not fsync'ed (a few ms per run on this machine): a
    record an OS crash leaves empty or torn fails :func:`verify_record` and its run is
    recomputed.

    Raises
    ------
    StorageError
        If the record cannot be written (``row`` is then a result no more: the run is lost,
        never recorded as failed).
    """
    body = json.loads(json.dumps({k: v for k, v in row.items() if k != "digest"}, default=float))
    row["digest"] = body["digest"] = record_digest(body)
    atomic_write_text(record_path(records_dir, key), json.dumps(body), False)


def read_bounded(path: Path, limit: int) -> bytes | None:
    """The bytes of ``path`` if it is a regular file of at most ``limit`` bytes.

    None if there is no file. A FIFO, device or folder is never opened (a FIFO would
    block, ``/dev/zero`` fill the memory).

    Raises
    ------
    ValueError
        If ``path`` is not a regular file or is larger than ``limit``.
    OSError
        If it cannot be read.
    """
    try:
        st = path.stat()
    except FileNotFoundError:
        return None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise ValueError(kind)
    if st.st_size > limit:
        raise ValueError(f"{st.st_size} bytes, over the {limit}-byte limit")
    with path.open("rb") as fh:
        data = fh.read(limit + 1)
    if len(data) > limit:
        raise ValueError(f"over the {limit}-byte limit")
    return data


def verify_record(path: Path, run_: Run, expected_hash: str) -> tuple[dict | None, str | None]:
    """``(record, None)`` if ``path`` holds ``run_``'s valid record, else ``(None, why)``.

    A missing file is ``(None, None)``: nothing to warn about.
    """
    try:
        data = read_bounded(path, MAX_RECORD_BYTES)
        if data is None:
            return None, None
        text = data.decode()
    except ValueError as exc:  # UnicodeDecodeError is one
        if isinstance(exc, UnicodeDecodeError):
            return None, "unreadable (not UTF-8)"
        return None, str(exc)
    except OSError as exc:
        return None, f"unreadable ({type(exc).__name__})"
    try:
        rec = json.loads(text)
    except ValueError:
        return None, "not valid JSON (truncated?)"
    if not isinstance(rec, dict):
        return None, f"a JSON {type(rec).__name__}, not a record"
    try:
        RecordModel.model_validate(rec)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "record"
        return None, f"{where}: {first['msg'].lower()} ({exc.error_count()} problem(s))"
    if rec["run_key"] != path.stem:
        return None, f"holds run {rec['run_key']!r}, not {path.stem!r}"
    if rec["scenario_hash"] != expected_hash:
        return None, "its scenario hash does not match the run's scenario"
    if rec.get("digest") != record_digest(rec):
        what = "no digest" if "digest" not in rec else "its contents do not match its digest"
        return None, f"{what} (edited or corrupted?)"
    if rec["status"] == "failed" and not rec["reason"]:
        return None, "a failed run without a reason"
    if rec["status"] == "failed" and rec["reason"].split(":")[0] in IO_ERRORS:
        return None, "failed on I/O, not in the simulation"
    return rec, None


LEADING = ["run_key", "controller", "preset", "status", "reason"]
#: Record-only fields: wall time and bookkeeping differ between reruns, runs.csv must not.
#: runs.csv's metric window of each run, after the metrics (end empty: the run's end).
WINDOW_COLUMNS = ("window_start_s", "window_end_s")
VOLATILE = ("wall_s", "trace_every", "scenario_hash", "digest", "trace_bytes", "trace_sha256")


def frame_keys(runs: list[Run], rows: dict[str, dict[str, Any]]) -> list[str]:
    """The run keys of runs.csv, in matrix order: each key once, only keys with a row."""
    return list(dict.fromkeys(r.key for r in runs if r.key in rows))


def build_frame(
    runs: list[Run], rows: dict[str, dict[str, Any]], model: str = "nominal"
) -> pd.DataFrame:
    """runs.csv in matrix order: keys and status, swept keys, metrics, their window
    (:data:`WINDOW_COLUMNS`), bookkeeping, and last the ``model`` the runs used
    (``nominal`` without ``--model``).

    A key listed twice in ``runs`` gives one row (at its first position).
    """
    import pandas as pd

    swept = list(runs[0].swept) if runs else []
    keys = frame_keys(runs, rows)
    frame = pd.DataFrame([rows[k] for k in keys])
    windows = {r.key: r.scenario.metrics.window_s for r in runs}  # the metrics' window
    frame["window_start_s"] = [float(windows[k][0]) for k in keys]
    frame["window_end_s"] = [np.nan if windows[k][1] is None else windows[k][1] for k in keys]
    cols = LEADING + swept + list(METRIC_COLUMNS) + list(WINDOW_COLUMNS)
    rest = [c for c in frame.columns if c not in cols and c not in VOLATILE]
    for c in cols:
        if c not in frame.columns:
            frame[c] = np.nan
    frame = frame[cols + [c for c in rest if c != "model"]]
    return frame.assign(model=model)


def write_frame(frame: pd.DataFrame, path: Path) -> None:
    atomic_write_text(path, frame.to_csv(index=False, float_format="%.10g"))


@functools.cache
def _frame_code() -> str:
    """This module's source hash and the pandas and numpy versions (what formats runs.csv)."""
    libs = [f"{lib}={library_version(lib)}" for lib in ("pandas", "numpy")]
    return ";".join([source_hash("study/records.py"), *libs])


def _rows_digest(
    runs: list[Run], rows: dict[str, dict[str, Any]], model: str = "nominal"
) -> str | None:
    """SHA-256 of what runs.csv is built from; None if a row holds a non-JSON value.

    Plain JSON values only (no ``default``): a numpy integer or bool of a freshly computed
    row is written to its record as a float, and a frame of the reread record would format
    it differently, so such rows get no digest and the next call rebuilds runs.csv.
    """
    swept = list(runs[0].swept) if runs else []
    data = {"code": _frame_code(), "swept": swept, "model": model}
    data["rows"] = [rows[k] for k in frame_keys(runs, rows)]
    try:
        text = json.dumps(data)
    except (TypeError, ValueError):
        return None
    return hashlib.sha256(text.encode()).hexdigest()


def _stamp_path(path: Path) -> Path:
    return path.with_name(f".{path.name}.stamp.json")


def write_runs_csv(
    path: Path, runs: list[Run], rows: dict[str, dict[str, Any]], model: str = "nominal"
) -> pd.DataFrame | None:
    """Write runs.csv of ``runs`` from ``rows`` (:func:`build_frame`, :func:`write_frame`).

    If ``path`` already holds exactly that file (its stamp's digest of the rows matches and
    so does the file's SHA-256) nothing is built or written.

    Returns
    -------
    pandas.DataFrame or None
        The frame written, or None when the file on disk was already up to date.
    """
    path = Path(path)
    digest = _rows_digest(runs, rows, model)
    try:
        stamp = json.loads(_stamp_path(path).read_text())
        if (
            digest is not None
            and stamp["rows"] == digest
            and stamp["csv"] == hashlib.sha256(path.read_bytes()).hexdigest()
        ):
            return None
    except (OSError, ValueError, KeyError, TypeError):
        pass
    frame = build_frame(runs, rows, model)
    try:
        _stamp_path(path).unlink(missing_ok=True)  # never a stamp beside another file
    except OSError as exc:
        raise storage_error(_stamp_path(path), exc) from None
    write_frame(frame, path)
    if digest is not None:
        try:
            csv = hashlib.sha256(path.read_bytes()).hexdigest()
        except OSError as exc:
            raise storage_error(path, exc) from None
        atomic_write_text(_stamp_path(path), json.dumps({"rows": digest, "csv": csv}), False)
    return frame
