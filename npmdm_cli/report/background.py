"""Report experiments in a child process while the next experiment runs (``reproduce``).

``npmdm reproduce`` runs the catalogue's experiments one after the other and reports each
when its runs are done. Reporting in the same process leaves a core idle whenever either
stage cannot use both: the tail of a run matrix (three runs on two cores), the parent's
tables and pages, the last figure of a pool. :class:`BackgroundReports` hands each
finished experiment to one long-lived child process, while the parent goes on with the
next experiment's runs.

The child reports the experiments as a pipeline (:func:`_serve`): it writes an
experiment's tables and comparison as soon as it is handed over
(:func:`npmdm_cli.report.pages.report_stages`), queues its figures in one pool of worker
processes that lives as long as the child (:class:`_Figures`), and writes its pages once
they are drawn. So the figures of consecutive experiments follow each other in the pool
without a gap, the tables and pages of one are written while the figures of another are
drawn, and the workers are forked once, not once per experiment.

The child is forked before the first run, so it inherits no kernel or executor threads,
imports the report's modules while the parent starts its first runs (:func:`_warm`), and
leads its own process group: on an error or an interrupt of the parent the group
(the child and its figure workers) is killed, so nothing outlives the command. A report
that fails raises its exception in the parent, at the next hand-over or at the end.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import pickle
import signal
from collections import deque
from concurrent.futures import Future, ProcessPoolExecutor, wait
from pathlib import Path

from npmdm_cli.report.pages import report_stages
from npmdm_cli.study.executors.base import Interrupted
from npmdm_cli.util.workers import kill_pool, signals_held, worker_init

__all__ = ["BackgroundReports"]

#: How long the child waits for the oldest experiment's figures before it looks for a
#: newly handed-over experiment again (s).
POLL_S = 0.02


def _warm() -> None:
    """Import what every report needs (pandas, matplotlib, the figure and table modules).

    Done as soon as the child starts: the parent is then busy with its own imports and the
    first experiment's runs, one core's worth of work, so these imports use the other core
    instead of delaying the first report; the figure workers forked later inherit them.
    """
    # late on purpose: these pull pandas and matplotlib, imported here to use the idle core
    from npmdm_cli.report import plots, traces  # noqa: F401

    plots._mpl()


def _call(fn, args):
    return fn(*args)


class _Figures:
    """The child's figure workers: ``jobs`` processes, forked at the first figure."""

    def __init__(self, jobs: int) -> None:
        self.jobs = jobs
        self.pool: ProcessPoolExecutor | None = None

    def submit(self, fn, args) -> Future:
        if self.pool is None:
            self.pool = ProcessPoolExecutor(
                self.jobs,
                mp_context=multiprocessing.get_context("fork"),
                initializer=worker_init,
                initargs=(os.getpid(),),
            )
            with signals_held():  # the first submit forks every worker (util.workers)
                return self.pool.submit(_call, fn, args)
        return self.pool.submit(_call, fn, args)

    def shutdown(self) -> None:
        """Wait for the workers to exit (every figure is drawn by then)."""
        if self.pool is not None:
            self.pool.shutdown(wait=True)

    def kill(self) -> None:
        """Kill the workers at once, drawing none of the queued figures."""
        if self.pool is not None:
            kill_pool(self.pool)


class _Report:
    """One experiment in the child's pipeline: tables written, figures queued."""

    def __init__(self, item: str, figures: _Figures) -> None:
        self.item, self.futures, self.stale, self.finish = item, [], [], None
        self.error: BaseException | None = None
        try:
            from npmdm_cli.report import plots  # late: pandas, imported by _warm if needed

            tasks, self.finish = report_stages(Path(item))
            if figures.jobs <= 1:
                plots.run_tasks(tasks)
                return
            self.stale, units = plots.stale_units(tasks)
            self.futures = [figures.submit(fn, args) for fn, args, _ in units]
        except Exception as exc:  # noqa: BLE001 - handed to the parent, which raises it
            self.error = exc

    def drawn(self, timeout: float | None) -> bool:
        """True once every figure is drawn (or failed); waits up to ``timeout`` s."""
        return not wait(self.futures, timeout=timeout).not_done

    def done(self) -> tuple[str, object]:
        """Wait for the figures, write the pages: the message for the parent."""
        try:
            if self.error is not None:
                raise self.error
            for f in self.futures:
                f.result()  # a figure's failure
            from npmdm_cli.report import plots  # late: pandas

            plots.mark_rendered(self.stale)
            self.finish()
        except Exception as exc:  # noqa: BLE001 - handed to the parent, which raises it
            try:
                pickle.dumps(exc)
            except Exception:  # noqa: BLE001
                exc = RuntimeError(f"{type(exc).__name__}: {exc}")
            return ("error", exc)
        return ("done", self.item)


def _serve(conn, jobs: int, warm: bool) -> None:
    """The child: report each folder received, in a pipeline, until None (or the parent
    is gone).

    A folder handed over is prepared at once (its tables; its figures queued behind those
    of the folders before it); the oldest folder's pages are written, and the parent told,
    as soon as its figures are drawn. Replies come in the order the folders came.
    """
    with contextlib.suppress(OSError):
        os.setpgid(0, 0)
    # the parent decides about interrupts (it kills this process group); a SIGTERM sent
    # to this process alone ends it at once (the parent's handler, inherited by the fork,
    # would unwind it with a traceback)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if warm:
        _warm()
    figures = _Figures(jobs)
    pending: deque[_Report] = deque()
    try:
        while True:
            if pending and not conn.poll():
                if pending[0].drawn(POLL_S):
                    conn.send(pending.popleft().done())
                continue
            try:
                item = conn.recv()
            except EOFError:  # the parent died: nothing more to do
                figures.kill()
                return
            if item is None:
                while pending:
                    conn.send(pending.popleft().done())
                figures.shutdown()
                conn.send(("closed", None))
                return
            pending.append(_Report(item, figures))
    except BaseException:
        figures.kill()
        raise


class BackgroundReports:
    """Report experiments in one child process, in the order they are submitted.

    Use as a context manager: a normal exit waits for every report (and raises the first
    failure); an exception kills the child's process group.

    Parameters
    ----------
    jobs : int
        Worker processes the child draws the figures in (one pool for every experiment;
        1: the figures are drawn in the child itself).
    warm : bool, optional
        Import the report's modules at once (:func:`_warm`). Worth it when figures will be
        drawn; when every report is likely reused from its stamp, those imports are not
        needed at all (a reused report imports neither pandas nor matplotlib).
    """

    def __init__(self, jobs: int, warm: bool = True) -> None:

        ctx = multiprocessing.get_context("fork")
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_serve, args=(child, jobs, warm), name="npmdm-report")
        with signals_held():  # a signal during the fork would be lost (util.workers)
            self._proc.start()
        child.close()
        with contextlib.suppress(OSError):  # also here: no kill may precede the child's own
            os.setpgid(self._proc.pid, self._proc.pid)
        self._pending = 0

    def submit(self, results_dir: Path) -> None:
        """Queue ``results_dir`` for reporting; raise a failure of an earlier report."""
        self._collect(block=False)
        self._conn.send(str(results_dir))
        self._pending += 1

    def _collect(self, block: bool) -> None:
        while self._pending and (block or self._conn.poll()):
            try:
                status, payload = self._conn.recv()
            except EOFError:
                self._proc.join(5)
                code = self._proc.exitcode
                if code is not None and -code in (signal.SIGINT, signal.SIGTERM):
                    raise Interrupted(-code) from None  # the report was signalled, not broken
                raise RuntimeError(
                    f"the report process ended unexpectedly (exit code {self._proc.exitcode})"
                ) from None
            self._pending -= 1
            if status == "error":
                raise payload

    def close(self) -> None:
        """Wait for every queued report, then for the child to exit."""
        self._collect(block=True)
        self._conn.send(None)
        with contextlib.suppress(EOFError):
            self._conn.recv()
        self._proc.join()
        self._conn.close()

    def kill(self) -> None:
        """Kill the child and its figure workers (its process group), then reap it."""
        for kill in (lambda: os.killpg(self._proc.pid, signal.SIGKILL), self._proc.kill):
            with contextlib.suppress(OSError):
                kill()
        self._proc.join()
        self._conn.close()

    def __enter__(self) -> BackgroundReports:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            try:
                self.close()
            except BaseException:
                self.kill()
                raise
        else:
            self.kill()
