"""The package's version and the one hash of its own source files.

Two things key on the source: a run's key (:data:`npmdm_cli.study.matrix.CODE_FINGERPRINT`,
so a changed kernel never reuses a stale record) and numba's cache folder (numba watches
only the file of a jitted function, not the njit functions it inlines from other files),
which lives under :func:`cache_root`. Both call :func:`source_hash`. Standard library only:
it runs at import time.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

#: The package version (``npmdm --version``, manifests); kept here, at the bottom layer,
#: so that no module has to import the package root (which loads the API on demand).
__version__ = "0.1.0"

__all__ = ["PACKAGE_ROOT", "cache_root", "source_hash"]

PACKAGE_ROOT = Path(__file__).resolve().parent


def source_hash(*parts: str, suffixes: tuple[str, ...] = (".py",), length: int = 16) -> str:
    """SHA-256 of the package files under ``parts``, names and contents.

    Parameters
    ----------
    *parts : str
        Subfolders or files of the package (``"engine"``, ``"cli.py"``); none means
        the whole package. A part that does not exist is skipped.
    suffixes : tuple of str, optional
        File suffixes hashed (``__pycache__`` is always left out).
    length : int, optional
        Hex digits returned.

    Returns
    -------
    str
        The first ``length`` hex digits of the SHA-256 of every selected file's path
        (relative to the package, POSIX spelling) and bytes, in sorted path order.

    Examples
    --------
    >>> len(source_hash("engine", length=12))
    12
    """
    roots = [PACKAGE_ROOT / part for part in parts] or [PACKAGE_ROOT]
    files: set[Path] = set()
    for root in roots:
        candidates = root.rglob("*") if root.is_dir() else [root] if root.is_file() else []
        files.update(p for p in candidates if p.suffix in suffixes and "__pycache__" not in p.parts)
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(path.relative_to(PACKAGE_ROOT).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:length]


def cache_root() -> Path | None:
    """The package's folder in the user's cache: ``$XDG_CACHE_HOME/npmdm`` or ``~/.cache/npmdm``.

    Holds numba's compiled code. None if there is no home directory to put it in.
    Not created here.
    """
    base = os.environ.get("XDG_CACHE_HOME")
    try:
        return Path(base or Path.home() / ".cache") / "npmdm"
    except RuntimeError:  # Path.home() without HOME or a passwd entry
        return None


@functools.cache
def library_version(name: str) -> str:
    """The installed version of distribution ``name`` from its metadata, without importing
    it (``"none"`` if it is not installed); read once per process."""
    from importlib import metadata  # here: every start-up imports this module, few need it

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "none"
