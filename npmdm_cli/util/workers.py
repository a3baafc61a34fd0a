"""Worker processes that neither take Ctrl-C nor outlive their parent.

Shared by the run pool (:mod:`npmdm_cli.study.executors.pool`) and the report's figure
pool (:func:`npmdm_cli.report.plots.run_tasks`). Standard library only.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
from concurrent.futures import ProcessPoolExecutor

#: ``prctl`` option: the signal a Linux process gets when its parent dies.
PR_SET_PDEATHSIG = 1
#: The signals the CLI turns into exceptions (Ctrl-C, and SIGTERM: ``cli.app``).
STOP_SIGNALS = frozenset({signal.SIGINT, signal.SIGTERM})


@contextlib.contextmanager
def signals_held():
    """Hold SIGINT and SIGTERM while worker processes are forked; act on them after.

    A Python signal handler that raises while ``os.fork()`` runs its at-fork hooks (the
    logging module registers some) has its exception ignored ("Exception ignored in
    _releaseLock"): the Ctrl-C would be lost and the command would run on. Inside the
    block both signals only record themselves; as it ends the previous handlers are back
    and each recorded signal goes to its handler, in ordinary code. (A signal mask would
    not do: another thread that does not block the signal still lets Python run the
    handler in the main thread.) Outside the main thread, where handlers cannot be set,
    it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got: list[int] = []
    old = {s: signal.signal(s, lambda signum, _frame: got.append(signum)) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        for s in dict.fromkeys(got):
            handler = old[s]
            if callable(handler):
                handler(s, None)
            elif handler != signal.SIG_IGN:
                os.kill(os.getpid(), s)


def worker_init(parent: int) -> None:
    """In a pool worker: ignore Ctrl-C (the parent stops the pool) and die with the parent.

    SIGTERM is reset to its default (a forked worker would otherwise inherit the CLI's
    handler and unwind with a traceback instead of ending).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl
        os._exit(1)


def kill_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued tasks and kill the workers at once (their tasks are lost)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(OSError, AttributeError):
            p.kill()
    for p in procs:
        with contextlib.suppress(OSError, AttributeError, ValueError, AssertionError):
            p.join(5)
