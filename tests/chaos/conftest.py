"""The chaos suite's warm interpreter (:mod:`zygote`), one per session, and the finished
experiment the storage and hostile-input cases start from."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from chaos_helpers import ZYGOTE, env, records  # tests/chaos/chaos_helpers.py
from hostile_helpers import CONFIG, npmdm  # tests/chaos/hostile_helpers.py


@pytest.fixture(scope="session", autouse=True)
def zygote():
    """Start the zygote; without it (or with NPMDM_CHAOS_EXEC=1) commands exec afresh."""
    if os.environ.get("NPMDM_CHAOS_EXEC") == "1":
        yield None
        return
    folder = tempfile.mkdtemp(prefix="npmdm-zygote-")
    path = os.path.join(folder, "socket")
    proc = subprocess.Popen(
        [sys.executable, str(Path(__file__).with_name("zygote.py")), path],
        env=env(), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    ready = proc.stdout.readline().strip() == "ready"
    if ready:
        ZYGOTE["socket"] = path
    try:
        yield proc
    finally:
        ZYGOTE.clear()
        with (
            contextlib.suppress(OSError),
            socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET) as s,
        ):
            s.connect(path)
            socket.send_fds(s, [b""], [])
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        with contextlib.suppress(OSError):
            os.unlink(path)
            os.rmdir(folder)


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished experiment with traces: 4 records, 4 traces, runs.csv."""
    root = tmp_path_factory.mktemp("chaos")
    (root / "chaos.yaml").write_text(CONFIG)
    res = npmdm("-q", "run", str(root / "chaos.yaml"), "--out", str(root / "done"),
                "--save-traces")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert len(records(root / "done")) == 4
    return root
