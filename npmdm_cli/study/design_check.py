"""The design check of ``npmdm validate``, without the solve for a design known to succeed.

:func:`~npmdm_cli.study.experiment.build_runs` checks every distinct design of a config
(Section 1.4.4: ``Q``/``R`` of Eq. 18-19, controllability Eq. 15, a stabilising solution of
the Riccati equation Eq. 16-17 and a Hurwitz ``A_m`` Eq. 42) by computing it. The solve
needs :mod:`scipy.linalg`, whose import is about half of a ``validate``'s CPU time (issue 10).

A design that succeeded once succeeds again for the same numbers, the same code and the
same libraries. :func:`check_design` therefore records each success as an empty file in
the user's cache directory (beside numba's, ``$XDG_CACHE_HOME/npmdm`` or
``~/.cache/npmdm``), named by the SHA-256 of

* :func:`~npmdm_cli.control.design.design_key` of the inputs (every number
  :func:`~npmdm_cli.control.design.design_controller` reads, bit for bit);
* :func:`~npmdm_cli.fingerprint.source_hash` of ``control/``, ``models/``,
  ``study/designs.py`` and this file (the design and everything it calls);
* the Python version, numpy's version and git revision, the bytes of the installed
  scipy's ``version.py`` (version and git revision), and the machine (architecture and
  host name: a home directory shared by several machines keeps one record per machine).

A design with a record is not computed again; any change of these inputs gives a new name
and so a fresh solve. Failures are never recorded: a failing design is computed every time
and raises its :class:`~npmdm_cli.control.design.DesignError`, word for word as without
this module; nor is a design whose solve shows a warning (scipy's perturbed Lyapunov
solve, say), so that every validate shows it. A cache that cannot be read or written only costs the solve. The records are
empty files, one per distinct design; deleting the folder is always safe.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import platform
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

from npmdm_cli.control.design import design_key
from npmdm_cli.fingerprint import cache_root, source_hash
from npmdm_cli.study.designs import design_inputs, make_design

if TYPE_CHECKING:
    from npmdm_cli.config.schema import ExperimentConfig

__all__ = ["check_design", "record_path"]

#: The package parts whose source decides whether a design succeeds.
DESIGN_SOURCES = ("control", "models", "study/designs.py", "study/design_check.py")


@functools.cache
def _environment() -> bytes:
    """What besides the inputs decides a design's outcome: source, libraries, machine."""
    import numpy as np

    spec = importlib.util.find_spec("scipy")  # finds scipy without importing it
    scipy_version = b"scipy not found"
    if spec is not None and spec.submodule_search_locations:
        try:
            scipy_version = (Path(spec.submodule_search_locations[0]) / "version.py").read_bytes()
        except OSError:
            pass
    parts = [
        source_hash(*DESIGN_SOURCES).encode(),
        sys.version.encode(),
        np.__version__.encode(),
        np.version.git_revision.encode(),
        scipy_version,
        platform.machine().encode(),
        platform.node().encode(),
    ]
    return b"\0".join(parts)


def record_path(cfg: ExperimentConfig) -> Path | None:
    """The file recording that the design of ``cfg`` succeeds (None without a cache folder)."""
    root = cache_root()
    if root is None:
        return None
    digest = hashlib.sha256(_environment())
    digest.update(repr(design_key(*design_inputs(cfg))).encode())
    return root / "designs" / digest.hexdigest()


def check_design(cfg: ExperimentConfig) -> None:
    """Raise :class:`~npmdm_cli.control.design.DesignError` if :func:`make_design` of ``cfg`` would.

    The design is computed unless a record says these exact inputs succeed with this
    code and these libraries (see the module docstring); a success is then recorded.
    """
    record = record_path(cfg)
    if record is not None and record.is_file():
        return
    with warnings.catch_warnings(record=True) as shown:  # the filters in force still apply
        make_design(cfg)  # raises DesignError, which is never recorded
    for w in shown:  # shown as without the catch; a design that warns warns every time
        warnings.showwarning(w.message, w.category, w.filename, w.lineno, w.file, w.line)
    if record is None or shown:
        return
    try:
        record.parent.mkdir(parents=True, exist_ok=True)
        record.touch()  # an empty file: there is nothing to be half-written
    except OSError:
        pass  # a read-only cache: the next validate solves again
