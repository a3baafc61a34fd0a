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
        compile_clock=lambda: compiled[0], compile_end=lambda: 8.0 if compiled[0] else None,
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
        "x", 2, stream=out, interval_s=0.0, clock=lambda: now[0],
        compile_clock=lambda: compiled[0], compile_end=lambda: -1.0,
    )  # fmt: skip
    now[0] = 3.0
    p.advance()
    assert out.getvalue().splitlines() == ["x: 1/2 runs (50%), 3 s elapsed, ETA 3 s"]


def _fake(total: int, compile_end: float | None, compiled: list[float] | None = None):
    now = [0.0]
    out = io.StringIO()
    spent = compiled if compiled is not None else [0.0]
    p = LineProgress(
        "six", total, stream=out, interval_s=0.0, clock=lambda: now[0],
        compile_clock=lambda: spent[0], compile_end=lambda: compile_end,
    )  # fmt: skip
    return p, now, out


def test_start_up_besides_the_compile_stays_out_of_the_first_eta() -> None:
    """A cold first run: 1.8 s of imports and design, 8.5 s of compile, then runs of
    0.04 s. The first line's ETA is the pace after the compile, not 9 s; later lines the
    pace after the first run."""
    p, now, out = _fake(6, compile_end=10.3, compiled=[8.5])
    now[0] = 10.34
    p.advance()
    for k in range(2, 7):
        now[0] = 10.34 + 0.04 * (k - 1)
        p.advance()
    lines = out.getvalue().splitlines()
    assert lines[0] == "six: 1/6 runs (17%), 10 s elapsed, ETA 0 s"
    assert all(line.endswith("ETA 0 s") for line in lines[1:-1])


def test_eta_paces_from_the_first_finished_run() -> None:
    """No compile seen (a warm cache): the imports before the first run still stay out of
    the ETA once a second run has finished."""
    p, now, out = _fake(10, compile_end=None)
    now[0] = 6.0  # 4 s of start-up, 2 s of run
    p.advance()
    now[0] = 8.0
    p.advance()
    assert out.getvalue().splitlines() == [
        "six: 1/10 runs (10%), 6 s elapsed, ETA 54 s",
        "six: 2/10 runs (20%), 8 s elapsed, ETA 16 s",
    ]


def test_a_burst_of_runs_is_one_batch_and_a_later_compile_stays_out() -> None:
    compiled = [0.0]
    p, now, out = _fake(8, compile_end=None, compiled=compiled)
    for t in (5.0, 5.01, 5.02, 5.03):  # a parallel batch reports 4 runs at once
        now[0] = t
        p.advance()
    now[0], compiled[0] = 12.0, 5.0  # a second specialisation: 5 s compile, 2 s of runs
    p.advance()
    p.advance()
    assert out.getvalue().splitlines()[-1] == "six: 6/8 runs (75%), 12 s elapsed, ETA 2 s"


def test_the_compile_end_is_recorded(monkeypatch) -> None:
    monkeypatch.setitem(jit._WATCH, "since", None)
    monkeypatch.setitem(jit._WATCH, "ended", 123.0)
    assert jit.last_compile_end() == 123.0
    monkeypatch.setitem(jit._WATCH, "since", 124.0)  # a compile in progress
    assert jit.last_compile_end() is None


def test_the_estimate_is_the_last_measured_compile(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert jit.estimated_compile_s() == (jit.DEFAULT_COMPILE_S, "default")
    jit._store(12.34)
    assert json.loads((tmp_path / "npmdm" / jit.COMPILE_RECORD).read_text()) == {"seconds": 12.3}
    assert jit.estimated_compile_s() == (12.3, "measured")
    (tmp_path / "npmdm" / jit.COMPILE_RECORD).write_text("not json")
    assert jit.estimated_compile_s() == (jit.DEFAULT_COMPILE_S, "default")


def test_reused_runs_stay_out_of_the_pace() -> None:
    """30 runs, 10 reused at once, the first computed one 5 s later (imports and its
    design), then 0.1 s per run: after the second computed run the ETA is that pace."""
    from npmdm_cli.progress import REUSED

    p, now, out = _fake(30, compile_end=None)
    for _ in range(10):
        p.advance({"run_key": "r", REUSED: True})
    now[0] = 5.0
    p.advance({"run_key": "c"})
    for k in range(12, 17):
        now[0] = 5.0 + 0.1 * (k - 11)
        p.advance({"run_key": "c"})
    lines = out.getvalue().splitlines()
    assert lines[9] == "six: 10/30 runs (33%), 0 s elapsed"  # no ETA from records read back
    assert lines[15] == "six: 16/30 runs (53%), 6 s elapsed, ETA 1 s"  # 14 x 0.1 s
