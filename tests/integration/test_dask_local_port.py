"""``--scheduler local`` beside another Dask cluster: no port warning, no exit code change.

distributed's scheduler binds its HTTP routes to port 8787 even with the dashboard off; a
second cluster on the machine (another user's, or a test's) made every local run print a
four-line ``UserWarning: Port 8787 is already in use``. The LocalCluster now binds a free
loopback port (``study/executors/dask_cluster.py``).
"""

from __future__ import annotations

import contextlib
import socket

import pytest
from helpers import (  # tests/integration/helpers.py
    run_cli,
    tiny_config,
    write_config,
)


def test_local_cluster_beside_a_busy_8787_prints_no_warning(tmp_path) -> None:
    pytest.importorskip("distributed")
    cfg = write_config(tmp_path / "busy.yaml", tiny_config(name="busy"))
    with contextlib.ExitStack() as stack:
        sock = stack.enter_context(socket.socket())
        try:
            sock.bind(("0.0.0.0", 8787))
            sock.listen()
        except OSError:
            pass  # already busy: the situation this test is about
        args = ("run", cfg, "--out", tmp_path / "out", "--scheduler", "local", "-j", "2")
        p = run_cli(*args, cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "already in use" not in p.stderr, p.stderr
    assert "Warning" not in p.stderr, p.stderr
