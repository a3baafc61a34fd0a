"""The trace figures, one module per figure; :mod:`npmdm_cli.report.traces` draws them.

:func:`source_hash` is part of every trace task's key, so a change to a figure's code
redraws it (the plot cache of :mod:`npmdm_cli.report.plots` hashes only its own module and
``traces.py``).
"""

from __future__ import annotations

from npmdm_cli.fingerprint import source_hash as fingerprint_hash


def source_hash() -> str:
    """Hash of the figure modules' source (:func:`npmdm_cli.fingerprint.source_hash`)."""
    return fingerprint_hash("report/figures")


__all__ = ["source_hash"]
