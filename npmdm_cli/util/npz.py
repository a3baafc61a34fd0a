"""Loading ``.npz`` files (traces) with every member checked before it is unpacked.

``np.load`` alone trusts the archive: a member's header may declare any shape (numpy then
allocates it), a deflated member of a few kilobytes may expand to gigabytes, and
``allow_pickle`` would run code from an object array. :func:`load_npz` reads only the
zip directory and each member's ``.npy`` header first, and refuses, with one line
(:class:`NpzError`), a file that is not regular, an archive over :data:`MAX_NPZ_BYTES`
unpacked, a member over :data:`MAX_RATIO` times its packed size (once it is over
:data:`RATIO_FLOOR_BYTES`), an object dtype, and a header whose shape does not match the
member's size (a truncated or forged member). Pickles are never loaded.
"""

from __future__ import annotations

import math
import os
import stat
import zipfile
from pathlib import Path

import numpy as np

__all__ = ["MAX_NPZ_BYTES", "MAX_RATIO", "NpzError", "load_npz"]

#: The largest unpacked archive [bytes]: the memory budget a run may need for its trace.
MAX_NPZ_BYTES = 2 << 30
#: The largest unpacked / packed size of a member over :data:`RATIO_FLOOR_BYTES`. Traces are
#: written uncompressed (ratio 1); deflated float signals shrink by ~16 %, a constant
#: signal up to ~1000x, which only a zip bomb reaches at that size.
MAX_RATIO = 100
#: Members up to this unpacked size are not ratio-checked [bytes].
RATIO_FLOOR_BYTES = 16 << 20


class NpzError(ValueError):
    """An ``.npz`` file that is not a trace that can be loaded safely (one line)."""


def _header(fh, name: str) -> tuple[tuple[int, ...], np.dtype, int]:
    """``(shape, dtype, header length)`` of one ``.npy`` member, from its header alone."""
    version = np.lib.format.read_magic(fh)
    if version == (1, 0):
        shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
    elif version in ((2, 0), (3, 0)):
        shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
    else:
        raise NpzError(f"member {name!r}: unknown .npy version {version}")
    return shape, dtype, fh.tell()


def load_npz(path: str | Path, names: set[str] | None = None) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` file (those in ``names``, or all), every member checked.

    Raises
    ------
    NpzError
        One line naming the file and the problem (see the module docstring).
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise NpzError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        raise NpzError(f"{path}: not a regular file")
    try:
        with zipfile.ZipFile(path) as zf:
            infos = [i for i in zf.infolist() if names is None or i.filename[:-4] in names]
            total = sum(i.file_size for i in infos)
            if total > MAX_NPZ_BYTES:
                raise NpzError(
                    f"{path}: {total} bytes unpacked, over the {MAX_NPZ_BYTES}-byte limit"
                )
            out: dict[str, np.ndarray] = {}
            for info in infos:
                name = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
                if not info.filename.endswith(".npy"):
                    raise NpzError(f"{path}: member {info.filename!r} is not an array (.npy)")
                ratio = info.file_size / max(1, info.compress_size)
                if info.file_size > RATIO_FLOOR_BYTES and ratio > MAX_RATIO:
                    raise NpzError(
                        f"{path}: member {name!r} expands {ratio:.0f}x to {info.file_size} "
                        f"bytes (limit {MAX_RATIO}x): refused as a zip bomb"
                    )
                with zf.open(info) as fh:
                    shape, dtype, head = _header(fh, name)
                    if dtype.hasobject:
                        raise NpzError(f"{path}: member {name!r} holds Python objects (pickle)")
                    need = math.prod(shape) * dtype.itemsize  # Python ints: no overflow
                    if need != info.file_size - head:
                        raise NpzError(
                            f"{path}: member {name!r}: its header says {need} bytes, it holds "
                            f"{info.file_size - head} (truncated or forged)"
                        )
                with zf.open(info) as fh:  # read_array reads the header again
                    out[name] = np.lib.format.read_array(fh, allow_pickle=False)
            return out
    except NpzError:
        raise
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, ValueError, OSError) as exc:
        why = " ".join(str(exc).split()) or type(exc).__name__
        raise NpzError(f"{path}: not a readable .npz file: {why}") from None
