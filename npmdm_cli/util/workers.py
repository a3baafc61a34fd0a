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
from concurrent.futures import ProcessPoolExecutor

#: ``prctl`` option: the signal a Linux process gets when its parent dies.
PR_SET_PDEATHSIG = 1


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
