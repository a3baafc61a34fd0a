"""A warm interpreter that forks one ``npmdm`` command per request (the chaos suite's runner).

Most of a chaos case's time was the start-up of its command: Python, numpy, pandas,
pydantic and typer imported again by each of some sixty processes on a shared 2-core
machine. This server imports them once; for each request it forks a *waiter*, which forks
the command and reports its exit status and peak memory. The command is a real process in
its own session, with its own stdin, stdout and stderr (passed over the socket), working
folder, environment and default signal handlers; it runs ``npmdm_cli.cli.main`` and ends
as the interpreter would (non-daemon threads joined, atexit handlers run, an uncaught
KeyboardInterrupt re-raised as SIGINT). Only the imports are shared.

Protocol (one SOCK_SEQPACKET connection per command): the client sends
``{"args", "cwd", "env"}`` as JSON with three file descriptors; the server answers
``{"pid"}`` when the command is started and ``{"code", "maxrss_kib"}`` when it ends.

Run as ``python zygote.py SOCKET_PATH``; it prints ``ready`` once it listens.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import sys
import threading
import traceback

#: What the commands import; loaded once here (a missing optional one is left out).
WARM = (
    "numpy",
    "pandas",
    "pydantic",
    "scipy.signal",
    "npmdm_cli.cli",
    "npmdm_cli.config.schema",
    "npmdm_cli.study.runner",
    "npmdm_cli.logs.commands",
    "matplotlib.pyplot",
)


def _command(request: dict, fds: list[int]) -> None:
    """In the forked command: become ``npmdm ARGS`` and never return."""
    os.setsid()
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
    for fd in fds:
        if fd > 2:
            os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    sys.argv = ["npmdm", *request["args"]]
    code: int = 0
    interrupted = False
    try:
        from npmdm_cli.cli import main

        main()
    except SystemExit as exc:
        if exc.code is None:
            code = 0
        elif isinstance(exc.code, int):
            code = exc.code
        else:
            print(exc.code, file=sys.stderr)
            code = 1
    except KeyboardInterrupt:
        traceback.print_exc()
        interrupted = True
    except BaseException:  # noqa: BLE001 - as the interpreter reports it
        traceback.print_exc()
        code = 1
    with contextlib.suppress(BaseException):
        threading._shutdown()  # type: ignore[attr-defined]
    import atexit

    with contextlib.suppress(BaseException):
        atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(BaseException):
            stream.flush()
    if interrupted:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGINT)
    os._exit(code)


def _waiter(conn: socket.socket, request: dict, fds: list[int]) -> None:
    """In the forked waiter: start the command, report its pid, then its end."""
    pid = os.fork()
    if pid == 0:
        conn.close()
        _command(request, fds)
    for fd in fds:
        os.close(fd)
    conn.send(json.dumps({"pid": pid}).encode())
    _, status, usage = os.wait4(pid, 0)
    end = {"code": os.waitstatus_to_exitcode(status), "maxrss_kib": usage.ru_maxrss}
    with contextlib.suppress(OSError):
        conn.send(json.dumps(end).encode())
    os._exit(0)


def serve(path: str) -> None:
    for name in WARM:
        with contextlib.suppress(Exception):
            __import__(name)
    server = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    server.bind(path)
    server.listen(16)
    print("ready", flush=True)
    waiters: set[int] = set()
    while True:
        conn, _ = server.accept()
        message, fds, _, _ = socket.recv_fds(conn, 1 << 20, 3)
        if not message:  # the suite is done: reap the waiters (their CPU time counts)
            for pid in waiters:
                with contextlib.suppress(ChildProcessError):
                    os.waitpid(pid, 0)
            return
        pid = os.fork()
        if pid == 0:
            server.close()
            _waiter(conn, json.loads(message), fds)
        waiters.add(pid)
        for fd in fds:
            os.close(fd)
        conn.close()
        for pid in list(waiters):
            with contextlib.suppress(ChildProcessError):
                if os.waitpid(pid, os.WNOHANG)[0]:
                    waiters.discard(pid)


if __name__ == "__main__":
    serve(sys.argv[1])
