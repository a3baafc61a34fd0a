"""The signal behind an interruption, for the exit code ``128 + signum`` of a command.

SIGTERM raises a ``KeyboardInterrupt`` subclass carrying ``signum``
(:func:`npmdm_cli.cli.app.install_signal_handlers`); a fit interrupted inside a worker may
see that exception only as the cause or context of another one. Used by the calibration
and tuning sessions. Standard library only.
"""

from __future__ import annotations

import signal


def interrupting_signal(exc: BaseException | None) -> int:
    """The signal behind ``exc`` or its chain: SIGINT unless an exception there names one.

    Parameters
    ----------
    exc : BaseException or None
        The exception that ended the work (its ``__cause__`` and ``__context__`` are walked,
        each once).

    Returns
    -------
    int
        The ``signum`` of the first ``KeyboardInterrupt`` in the chain that has a non-zero
        one, else ``signal.SIGINT`` (Ctrl-C).
    """
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt) and getattr(exc, "signum", 0):
            return exc.signum
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return signal.SIGINT
