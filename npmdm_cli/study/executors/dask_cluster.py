"""The Dask executor: workers simulate, the client writes every record as it arrives.

``--scheduler local`` starts a LocalCluster; ``HOST:PORT`` connects to a running scheduler
(:class:`~npmdm_cli.study.executors.base.SchedulerError` when it cannot).
"""

from __future__ import annotations

import atexit
import contextlib
import logging
import signal
import threading
import time
from multiprocessing import resource_tracker
from pathlib import Path
from typing import Any

from npmdm_cli.control.laws import LAWS
from npmdm_cli.engine.plan import expect
from npmdm_cli.study.executors.base import (
    CONNECT_TIMEOUT_S,
    POLL_S,
    Interrupted,
    SchedulerError,
    Sink,
    StopFlag,
    worker_count,
)
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.rows import base_row, execute, failed_row, interrupted


def _dask_client(scheduler: str, workers: int, stop: StopFlag | None = None):
    """A connected Dask client (and its LocalCluster, or None), or :class:`SchedulerError`."""
    if scheduler == "local":
        return _local_cluster(workers, stop)
    Client = _distributed()[0]
    if "://" not in scheduler and ":" not in scheduler:
        raise SchedulerError(f"--scheduler {scheduler!r}: expected 'local' or HOST:PORT")
    return _connect(scheduler, Client, stop), None


def _distributed():
    """``(Client, LocalCluster)``, or :class:`SchedulerError` without Dask."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise SchedulerError("--scheduler needs Dask: pip install 'npmdm[dask]'") from None
    return Client, LocalCluster


def _local_cluster(workers: int, stop: StopFlag | None):
    """A client of a new LocalCluster, started on a thread while this one watches ``stop``.

    Starting the scheduler and its worker processes takes seconds, and a signal must end
    the command within 5 s at any point: the caller's handlers stay (a SIGINT ignored while
    the workers are spawned would be lost) and the flag is looked at every :data:`POLL_S`.
    On a signal the workers started so far are killed and the half-built cluster is left
    to the ending process. Once up, the workers ignore SIGINT, as pool workers do: a
    Ctrl-C at the terminal is the client's to handle.
    """
    Client, LocalCluster = _distributed()
    box: dict[str, Any] = {}

    def build() -> None:
        try:
            box["cluster"] = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                # no dashboard, but the scheduler's HTTP routes still bind a port (8787 by
                # default: a second cluster on the machine then warns); a free loopback one
                scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                silence_logs=logging.CRITICAL,  # failures are rows, not log tracebacks
            )
        except BaseException as exc:  # noqa: BLE001 - raised by the waiting thread
            box["error"] = exc

    builder = threading.Thread(target=build, name="npmdm-dask-local", daemon=True)
    builder.start()
    try:
        while builder.is_alive():
            if stop is not None:
                stop.check()
            builder.join(POLL_S)
    except BaseException:
        _abandon_local_cluster()
        raise
    if "error" in box:
        raise box["error"]
    cluster = box["cluster"]
    client = Client(cluster)
    with contextlib.suppress(Exception):
        client.run(_ignore_sigint)
    return client, cluster


def _ignore_sigint() -> None:
    """In a Dask worker: leave Ctrl-C to the client."""
    with contextlib.suppress(ValueError):  # not the worker's main thread
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _abandon_local_cluster() -> None:
    """Kill our LocalCluster's workers and drop distributed's atexit close of it, which
    would wait for them and print a traceback as the process ends."""
    _silence_dask_logs()  # for good: the process is ending, with one line
    _kill_children()
    with contextlib.suppress(Exception):
        from distributed.deploy import spec  # late: dask is optional

        atexit.unregister(spec.close_clusters)


#: Seconds the connect waits beyond the client's own timeout before it gives up on it.
_GRACE_S = 2.0


def _connect(scheduler: str, client_cls, stop: StopFlag | None):
    """``client_cls(scheduler)`` within :data:`CONNECT_TIMEOUT_S` (plus a grace), handshake included.

    Dask's own timeout covers the TCP connect only: a server that accepts the connection
    and never speaks Dask's protocol (a web dashboard) keeps the constructor waiting for
    ever. So the client is built on a daemon thread, and this thread waits for it in
    :data:`POLL_S` steps, looking at the interrupt flag between them; a client that comes
    late is closed by that thread itself.
    """
    box: dict[str, Any] = {}
    gave_up = threading.Event()

    def build() -> None:
        try:
            client = client_cls(scheduler, timeout=CONNECT_TIMEOUT_S)
        except BaseException as exc:  # noqa: BLE001 - reported by the waiting thread
            box["error"] = exc
            return
        if gave_up.is_set():  # nobody waits for it any more
            with contextlib.suppress(Exception):
                client.close(timeout=1)
            return
        box["client"] = client

    builder = threading.Thread(target=build, name="npmdm-dask-connect", daemon=True)
    builder.start()
    # the client's own timeout (a refused connection, retried) must be able to end first:
    # without the grace a loaded machine reported a refused port as a silent server
    deadline = time.monotonic() + CONNECT_TIMEOUT_S + _GRACE_S
    try:
        while builder.is_alive() and time.monotonic() < deadline:
            if stop is not None:
                stop.check()
            builder.join(POLL_S)
    except BaseException:
        gave_up.set()
        raise
    if builder.is_alive():
        gave_up.set()
        raise SchedulerError(
            f"--scheduler {scheduler}: no Dask scheduler answered within "
            f"{CONNECT_TIMEOUT_S} s (something accepts connections there, but does not "
            "speak Dask's protocol)"
        )
    if "client" in box:
        return box["client"]
    exc = box.get("error")
    why = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
    raise SchedulerError(
        f"--scheduler {scheduler}: cannot connect within {CONNECT_TIMEOUT_S} s ({why})"
    )


def dask(
    todo: list[Run],
    jobs: int,
    scheduler: str,
    sink: Sink,
    trace_dir: str | None,
    stop: StopFlag,
) -> None:
    """Run on Dask: workers simulate, the client writes every record as it arrives.

    A lost worker's tasks are retried once by Dask (``retries=1``). Traces are written by
    the workers into ``trace_dir``, which must then be on a file system they share.
    """
    client, cluster = _dask_client(scheduler, worker_count(jobs, len(todo)), stop)
    from dask.distributed import wait as dask_wait

    try:
        futures = client.map(
            execute_expecting,
            todo,
            trace_dir=Path(trace_dir) if trace_dir else None,
            laws=tuple(sorted({LAWS[r.ctrl.law] for r in todo})),
            pure=False,
            retries=1,
        )
        by_future = dict(zip(futures, todo, strict=True))
        pending = set(futures)
        while pending:
            stop.check()
            try:
                done = dask_wait(list(pending), timeout=POLL_S, return_when="FIRST_COMPLETED").done
            except TimeoutError:  # nothing finished yet: look at the flag again
                continue
            for fut in done:
                pending.discard(fut)
                r = by_future[fut]
                try:
                    row = _dask_result(fut, stop)
                except Exception as exc:  # noqa: BLE001 - a lost task is a failed run
                    if interrupted(exc):
                        raise Interrupted(signal.SIGINT) from None
                    row = failed_row(r, base_row(r), exc)
                    row["reason"] = f"dask: {row['reason']}"
                    row["noise_seed"] = str(r.noise_seed)
                    sink.finished(r, row, write=False)
                else:
                    sink.finished(r, row)
    except BaseException:
        if cluster is not None:  # stop our LocalCluster's workers at once
            _abandon_local_cluster()
        else:
            _silence_dask_logs()  # for good: the process is ending, with one line
        # a signal must end the command within 5 s: the close is not waited for long
        _close_quietly(client, cluster, wait_s=2.0)
        raise
    _close_quietly(client, cluster)


def execute_expecting(r: Run, trace_dir: Path | None, laws: tuple[int, ...]) -> dict[str, Any]:
    """On a worker: note the matrix's law codes (:func:`~npmdm_cli.engine.plan.expect`),
    then run ``r``.

    A worker process does not share the client's plan, so without it a worker given runs
    of a robust and a thesis law would compile both loops.
    """
    expect(laws)
    return execute(r, trace_dir=trace_dir)


def _dask_result(fut, stop: StopFlag) -> Any:
    """``fut.result()``, looking at the flag meanwhile (a killed worker's result waits for
    a recomputation that may never come)."""
    while True:
        stop.check()
        try:
            return fut.result(timeout=5 * POLL_S)
        except TimeoutError:
            continue


def _kill_children(rounds: int = 5, wait_s: float = 1.0) -> None:
    """SIGKILL the LocalCluster's workers: every descendant but the resource tracker.

    In rounds, each reaped before the next: a nanny may start a new worker between the
    listing and its own death, and that worker would outlive us (an orphan).
    """
    import psutil  # installed with the optional distributed

    tracker = getattr(resource_tracker._resource_tracker, "_pid", None)
    for _ in range(rounds):
        victims = [c for c in psutil.Process().children(recursive=True) if c.pid != tracker]
        if not victims:
            return
        for child in victims:
            with contextlib.suppress(psutil.Error):
                child.kill()
        psutil.wait_procs(victims, timeout=wait_s)


_DASK_LOGGERS = ("distributed", "tornado", "asyncio")


def _silence_dask_logs() -> list[int]:
    """Silence the loggers that print Dask's shutdown tracebacks; return their levels."""
    quiet = [logging.getLogger(n) for n in _DASK_LOGGERS]
    levels = [lg.level for lg in quiet]
    for lg in quiet:
        lg.setLevel(logging.CRITICAL + 1)
    return levels


def _close_quietly(client, cluster, wait_s: float = 3 * CONNECT_TIMEOUT_S) -> None:
    """Close the client and cluster with Dask's shutdown noise (tracebacks) silenced,
    waiting at most ``wait_s`` (the closing thread is a daemon: the process may end first)."""
    quiet = [logging.getLogger(n) for n in _DASK_LOGGERS]
    levels = _silence_dask_logs()

    def close() -> None:
        with contextlib.suppress(Exception):
            client.close(timeout=CONNECT_TIMEOUT_S)
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close(timeout=CONNECT_TIMEOUT_S)

    try:  # bounded: a cluster whose workers were killed may never answer
        closer = threading.Thread(target=close, daemon=True)
        closer.start()
        closer.join(wait_s)
    finally:
        for lg, level in zip(quiet, levels, strict=True):
            lg.setLevel(level)
