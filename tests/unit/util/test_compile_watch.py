"""The first compile: the estimate it announces, and the progress ETA that leaves it out."""

from __future__ import annotations

import io
import json

from npmdm_cli.progress import LineProgress
from npmdm_cli.util import jit


def test_eta_leaves_the_compile_out() -> None:
    now, compiled = [0.0], [0.0]
    out = io.StringIO()
    p = LineProgress(
        "sine_sweep", 4, stream=out, interval_s=0.0, clock=lambda: now[0],
        compile_clock=lambda: compiled[0],
    )  # fmt: skip
    now[0], compiled[0] = 10.0, 8.0  # the first run: 8 s of compile, 2 s of simulation
    p.advance()
    now[0] = 12.0  # the second run: 2 s
    p.advance()
    lines = out.getvalue().splitlines()
    assert lines == [
        "sine_sweep: 1/4 runs (25%), 10 s elapsed, ETA 6 s",
        "sine_sweep: 2/4 runs (50%), 12 s elapsed, ETA 4 s",
    ]


def test_compile_before_the_display_is_not_subtracted() -> None:
    now, compiled = [0.0], [30.0]  # compiled for 30 s before this display started
    out = io.StringIO()
    p = LineProgress(
        "x", 2, stream=out, interval_s=0.0, clock=lambda: now[0], compile_clock=lambda: compiled[0]
    )
    now[0] = 3.0
    p.advance()
    assert out.getvalue().splitlines() == ["x: 1/2 runs (50%), 3 s elapsed, ETA 3 s"]


def test_the_estimate_is_the_last_measured_compile(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert jit.estimated_compile_s() == (jit.DEFAULT_COMPILE_S, "default")
    jit._store(12.34)
    assert json.loads((tmp_path / "npmdm" / jit.COMPILE_RECORD).read_text()) == {"seconds": 12.3}
    assert jit.estimated_compile_s() == (12.3, "measured")
    (tmp_path / "npmdm" / jit.COMPILE_RECORD).write_text("not json")
    assert jit.estimated_compile_s() == (jit.DEFAULT_COMPILE_S, "default")
