"""Helpers of the chaos suite: the CLI as a process in its own session, a fake scheduler,
read-only folders, and the checks every case makes (exit code, time, memory, no exit 3,
no traceback, no process of the session left).

Commands are forked from a warm interpreter (:mod:`zygote`, started once per session by
``conftest.py``): the same process, session, pipes and signals as ``python -m
npmdm_cli.cli``, without importing numpy, pandas and pydantic again for every case. Set
``NPMDM_CHAOS_EXEC=1`` to start every command with a fresh interpreter instead.
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import select
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "integration"))  # as pytest imports it there
from helpers import cli_cmd as cmd  # noqa: E402 (tests/integration/helpers.py)
from helpers import subprocess_env as env  # noqa: E402
from helpers import tiny_config, write_config  # noqa: E402, F401 (re-exported)

#: Peak resident memory one command may reach [bytes].
MEMORY_BOUND = 1 << 30
#: Seconds a signalled command may take to end.
SIGNAL_BOUND_S = 5.0
#: Seconds to wait for a command to reach the point where the signal is sent: a cold numba
#: cache compiles the kernel first, on a shared machine.
REACH_S = 600.0


@dataclass
class Outcome:
    code: int
    stdout: str
    stderr: str
    wall_s: float
    maxrss_kib: int | None = None


def check(o: Outcome, code: int, bound_s: float | None = None) -> Outcome:
    """The common assertions: this exit code, never 3, no traceback, within ``bound_s``."""
    info = f"exit {o.code} in {o.wall_s:.1f} s\nstdout:\n{o.stdout[-2000:]}\nstderr:\n{o.stderr[-3000:]}"
    assert o.code != 3, info
    assert "Traceback" not in o.stderr and "Traceback" not in o.stdout, info
    assert o.code == code, info
    if bound_s is not None:
        assert o.wall_s <= bound_s, info
    if o.maxrss_kib is not None:
        assert o.maxrss_kib * 1024 < MEMORY_BOUND, f"{o.maxrss_kib / 1024:.0f} MiB\n{info}"
    return o


class Forked:
    """A command forked by the zygote, with the part of :class:`subprocess.Popen` the suite
    uses: ``pid``, ``stdout``, ``stderr``, ``returncode``, ``poll``, ``wait``,
    ``communicate``, ``send_signal``, and ``maxrss_kib`` (its peak memory) once ended."""

    def __init__(self, args: list[str], cwd: Path, environ: dict[str, str], stdout: Any) -> None:
        self.args, self.returncode, self.maxrss_kib = args, None, None
        out_r, out_w = (
            os.pipe() if stdout == subprocess.PIPE else (None, os.open(os.devnull, os.O_WRONLY))
        )
        err_r, err_w = os.pipe()
        null = os.open(os.devnull, os.O_RDONLY)
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        self._sock.connect(ZYGOTE["socket"])
        request = {"args": [str(a) for a in args], "cwd": str(cwd), "env": environ}
        socket.send_fds(self._sock, [json.dumps(request).encode()], [null, out_w, err_w])
        for fd in (null, out_w, err_w):
            os.close(fd)
        self.pid = json.loads(self._sock.recv(1 << 16))["pid"]
        self.stdout = open(out_r, encoding="utf-8", errors="replace") if out_r is not None else None  # noqa: SIM115
        self.stderr = open(err_r, encoding="utf-8", errors="replace")  # noqa: SIM115

    def poll(self) -> int | None:
        if self.returncode is None and select.select([self._sock], [], [], 0)[0]:
            self._ended()
        return self.returncode

    def _ended(self) -> None:
        end = json.loads(self._sock.recv(1 << 16) or b'{"code": -9}')
        self.returncode, self.maxrss_kib = end["code"], end.get("maxrss_kib")
        self._sock.close()

    def wait(self, timeout: float | None = None) -> int:
        if self.returncode is None:
            if not select.select([self._sock], [], [], timeout)[0]:
                raise subprocess.TimeoutExpired(self.args, timeout)
            self._ended()
        return self.returncode

    def send_signal(self, signum: int) -> None:
        if self.returncode is None:
            os.kill(self.pid, signum)

    def communicate(self, timeout: float | None = None) -> tuple[str, str]:
        """Read both pipes to their end (as Popen does: workers that hold them count) and
        wait for the exit."""
        texts: dict[str, str] = {}
        streams = {
            k: f for k, f in (("out", self.stdout), ("err", self.stderr)) if f and not f.closed
        }
        readers = [
            threading.Thread(target=lambda k=k, f=f: texts.__setitem__(k, f.read()), daemon=True)
            for k, f in streams.items()
        ]
        for r in readers:
            r.start()
        deadline = None if timeout is None else time.monotonic() + timeout
        for r in readers:
            r.join(None if deadline is None else max(0.0, deadline - time.monotonic()))
            if r.is_alive():
                raise subprocess.TimeoutExpired(self.args, timeout)
        self.wait(None if deadline is None else max(0.0, deadline - time.monotonic()))
        for f in streams.values():
            f.close()
        return texts.get("out", ""), texts.get("err", "")


#: The zygote's socket, set by ``conftest.py`` (empty: start fresh interpreters).
ZYGOTE: dict[str, str] = {}


def spawn(*args: Any, cwd: Path, stdout: Any = subprocess.PIPE) -> Forked | subprocess.Popen:
    """``npmdm ARGS`` in its own session: forked by the zygote, or a fresh interpreter."""
    if ZYGOTE and os.environ.get("NPMDM_CHAOS_EXEC") != "1":
        return Forked(list(args), cwd, env(), stdout)
    return subprocess.Popen(
        cmd(*args), cwd=cwd, env=env(), stdout=stdout, stderr=subprocess.PIPE, text=True,
        start_new_session=True,
    )  # fmt: skip


def peak_kib(proc: Forked | subprocess.Popen) -> int:
    """The ended command's peak memory [KiB]; for a fresh interpreter, the largest of every
    child so far (an upper bound)."""
    return (
        getattr(proc, "maxrss_kib", None) or resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    )


def npmdm(*args: Any, cwd: Path, timeout: float = REACH_S) -> Outcome:
    """Run ``npmdm ARGS`` to its end; its outcome (exit code, output, time, peak memory)."""
    t0 = time.monotonic()
    proc = spawn(*args, cwd=cwd)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail(f"npmdm {' '.join(map(str, args))}: still running after {timeout} s")
    return Outcome(proc.returncode, out, err, time.monotonic() - t0, peak_kib(proc))


def session_alive(sid: int) -> list[int]:
    """Processes of session ``sid`` still alive (zombies aside)."""
    alive = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        with contextlib.suppress(OSError, ValueError, IndexError):
            stat = (entry / "stat").read_text()
            fields = stat[stat.rindex(")") + 2 :].split()
            if int(fields[3]) == sid and fields[0] != "Z":
                alive.append(int(entry.name))
    return alive


@contextlib.contextmanager
def started(*args: Any, cwd: Path, stdout: Any = subprocess.PIPE) -> Iterator[subprocess.Popen]:
    """``npmdm ARGS`` in its own session; the whole session is killed whatever happens."""
    proc = spawn(*args, cwd=cwd, stdout=stdout)
    try:
        yield proc
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        with contextlib.suppress(ValueError, subprocess.TimeoutExpired):
            proc.communicate(timeout=30)


def wait_until(proc: subprocess.Popen, ready: Callable[[], bool], what: str) -> None:
    """Poll ``ready`` until true; fail if the command ends first or after :data:`REACH_S`."""
    deadline = time.monotonic() + REACH_S
    while not ready():
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"ended (exit {proc.returncode}) before {what}:\n{out}\n{err}")
        if time.monotonic() > deadline:
            pytest.fail(f"not {what} after {REACH_S} s")
        time.sleep(0.02)


def signal_and_wait(proc: subprocess.Popen, signum: int) -> Outcome:
    """Send ``signum`` to the command alone; its outcome, timed from the signal. Afterwards
    no process of its session may be left (no orphaned worker)."""
    t0 = time.monotonic()
    proc.send_signal(signum)
    try:
        out, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail(f"still running 60 s after {signal.Signals(signum).name}")
    wall = time.monotonic() - t0
    # killed by the signal itself once the interpreter is shutting down (its handlers are
    # then the defaults): the same status to a shell, 128 + signum
    code = 128 - proc.returncode if proc.returncode < 0 else proc.returncode
    deadline = time.monotonic() + 2.0  # the kernel reaps the killed workers
    while (left := session_alive(proc.pid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not left, f"processes left in the session: {left}\n{err}"
    return Outcome(code, out or "", err or "", wall, peak_kib(proc))


def records(out: Path) -> dict[str, dict]:
    """Every record under ``out/runs`` parsed, naming its own key and carrying a valid
    digest (a torn or altered one fails the test); what is not a regular file is skipped."""
    from npmdm_cli.study.records import record_digest

    found = {}
    for p in sorted((out / "runs").glob("*.json")):
        if not p.is_file():
            continue
        doc = json.loads(p.read_text())
        assert doc["run_key"] == p.stem, p
        assert doc["digest"] == record_digest(doc), p
        found[p.stem] = doc
    return found


class FakeScheduler:
    """A TCP server on 127.0.0.1 that accepts connections but is not Dask.

    ``answer`` True: it answers at once like a web page; False: it reads and never answers,
    as a web server waiting for the end of a request line does. Counts the connections.
    """

    def __init__(self, answer: bool = False) -> None:
        self.answer = answer
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.address = f"127.0.0.1:{self.sock.getsockname()[1]}"
        self.accepted = 0
        self._conns: list[socket.socket] = []
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.accepted += 1
            self._conns.append(conn)
            if not self.answer:
                continue
            with contextlib.suppress(OSError):
                conn.sendall(b"HTTP/1.1 200 OK\r\nContent-Type: text/html\r\n\r\n<html>")

    def close(self) -> None:
        for c in self._conns:
            with contextlib.suppress(OSError):
                c.close()
        self.sock.close()


@contextlib.contextmanager
def read_only_dir(path: Path, fill: Callable[[Path], None] | None = None) -> Iterator[Path]:
    """A read-only folder: a small tmpfs remounted read-only (root only), after ``fill``.

    As root, permissions do not stop a write, so only a read-only mount makes one fail;
    skipped, with the reason, where mounting is not allowed.
    """
    path.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0:
        pytest.skip("a read-only tmpfs needs root (mount)")
    try:
        subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=16m", "tmpfs", str(path)],
            check=True, capture_output=True, timeout=10,
        )  # fmt: skip
    except (OSError, subprocess.SubprocessError) as exc:
        pytest.skip(f"cannot mount a tmpfs here: {exc}")
    try:
        if fill is not None:
            fill(path)
        subprocess.run(["mount", "-o", "remount,ro", str(path)], check=True, timeout=10)
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], capture_output=True, timeout=10)
