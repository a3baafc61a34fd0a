"""Helpers of the chaos suite: the CLI as a subprocess in its own session, a fake scheduler,
read-only folders, and the checks every case makes (exit code, time, no exit 3, no
traceback, no process of the session left)."""

from __future__ import annotations

import contextlib
import json
import os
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
import yaml

REPO = Path(__file__).resolve().parents[2]
#: Seconds a signalled command may take to end (issue 22, item 1).
SIGNAL_BOUND_S = 5.0
#: Seconds to wait for a command to reach the point where the signal is sent: a cold numba
#: cache compiles the kernel first, on a shared machine.
REACH_S = 600.0


def tiny_config(**top: Any) -> dict[str, Any]:
    """A small valid config: 0.05 s at 10 kHz, two controllers."""
    cfg: dict[str, Any] = {
        "name": "chaos",
        "duration_s": 0.05,
        "sample_time_s": 1e-4,
        "controllers": ["pi_sfc", "dfmrac"],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    }
    cfg.update(top)
    return cfg


def write_config(path: Path, cfg: dict[str, Any]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def env() -> dict[str, str]:
    out = dict(os.environ)
    out["CI"] = "1"  # no progress bar
    out["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), out.get("PYTHONPATH")) if p)
    out.pop("NPMDM_DEBUG", None)
    return out


def cmd(*args: Any) -> list[str]:
    return [sys.executable, "-m", "npmdm_cli.cli", *[str(a) for a in args]]


@dataclass
class Outcome:
    code: int
    stdout: str
    stderr: str
    wall_s: float


def check(o: Outcome, code: int, bound_s: float | None = None) -> Outcome:
    """The common assertions: this exit code, never 3, no traceback, within ``bound_s``."""
    info = f"exit {o.code} in {o.wall_s:.1f} s\nstdout:\n{o.stdout[-2000:]}\nstderr:\n{o.stderr[-3000:]}"
    assert o.code != 3, info
    assert "Traceback" not in o.stderr and "Traceback" not in o.stdout, info
    assert o.code == code, info
    if bound_s is not None:
        assert o.wall_s <= bound_s, info
    return o


def npmdm(*args: Any, cwd: Path, timeout: float = REACH_S) -> Outcome:
    t0 = time.monotonic()
    p = subprocess.run(
        cmd(*args), cwd=cwd, env=env(), capture_output=True, text=True, timeout=timeout
    )
    return Outcome(p.returncode, p.stdout, p.stderr, time.monotonic() - t0)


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
    proc = subprocess.Popen(
        cmd(*args), cwd=cwd, env=env(), stdout=stdout, stderr=subprocess.PIPE, text=True,
        start_new_session=True,
    )  # fmt: skip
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
    return Outcome(code, out or "", err or "", wall)


def records(out: Path) -> dict[str, dict]:
    """Every record under ``out/runs`` parsed (a torn one fails the test)."""
    found = {}
    for p in sorted((out / "runs").glob("*.json")):
        if not p.is_file():
            continue
        doc = json.loads(p.read_text())
        assert doc["run_key"] == p.stem, p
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
