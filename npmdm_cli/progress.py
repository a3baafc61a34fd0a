"""Progress of a run matrix: a rich bar on a terminal, a line every few seconds otherwise.

On a terminal (stderr is a TTY and ``CI`` is unset) :func:`progress` shows a transient
rich bar with done/total and the time left. Piped or in CI it writes one plain line to
stderr every :data:`LINE_INTERVAL_S` seconds (and one when the last run finishes)::

    sine_sweep: 12/36 runs (33 %), 10 s elapsed, ETA 20 s

The ETA is the time per finished run times the runs left, with the one-time start-up
left out: the first run also pays for importing numba and the engine, loading or
compiling the kernel and building the first design, which the later runs do not. Once
runs have finished at two moments the pace is measured from the first of them on
(:meth:`LineProgress.line`), so no start-up cost enters it; before that, from the end of
the kernel compile if one happened while the display was shown
(:func:`npmdm_cli.util.jit.last_compile_end`). Compile time after the first finished run
(another specialisation of the kernel) is left out as well (:func:`compile_seconds`).
While a progress display is active the first compile of the process says so in one line
(:func:`npmdm_cli.util.jit.watch_compiles`).
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any, TextIO

__all__ = [
    "ANNOUNCING",
    "LINE_INTERVAL_S",
    "LineProgress",
    "compile_end",
    "compile_seconds",
    "plural",
    "progress",
]

#: Progress displays active now; while > 0 the first kernel compile of the process says so
#: (:mod:`npmdm_cli.util.jit` reads it; the two modules are siblings and import neither).
ANNOUNCING = [0]


def compile_seconds() -> float:
    """Seconds this process has spent compiling the kernel (0 if the engine is not loaded)."""
    jit = sys.modules.get("npmdm_cli.util.jit")
    return jit.compile_seconds() if jit is not None else 0.0


def compile_end() -> float | None:
    """``time.monotonic()`` at the end of this process's last kernel compile, or None."""
    jit = sys.modules.get("npmdm_cli.util.jit")
    return jit.last_compile_end() if jit is not None else None


#: Runs reported within this many seconds of the first finished run are its batch (a
#: parallel batch reports its runs in a burst): the pace is measured after them.
SAME_MOMENT_S = 0.05

LINE_INTERVAL_S = 5.0
"""Seconds between two progress lines when stderr is not a terminal."""


def plural(n: int, word: str) -> str:
    """``plural(1, "run")`` -> ``"1 run"``, ``plural(2, "run")`` -> ``"2 runs"``."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.0f} s"
    minutes, sec = divmod(int(round(seconds)), 60)
    if minutes < 60:
        return f"{minutes} min {sec:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


#: The key of a row :func:`~npmdm_cli.study.runner.run_records` read back instead of computing.
REUSED = "_reused"


class LineProgress:
    """Plain-text progress: one line per :data:`LINE_INTERVAL_S` seconds, and at the end.

    Parameters
    ----------
    label : str
        Shown first on each line (the experiment's name).
    total : int
        Number of runs.
    stream : TextIO, optional
        Where the lines go (default ``sys.stderr``).
    interval_s : float, optional
        Least time between two lines.
    clock : callable, optional
        Monotonic clock in seconds (a parameter so that tests need not sleep).
    compile_clock : callable, optional
        Seconds spent compiling the kernel so far, left out of the ETA (default
        :func:`compile_seconds`).
    compile_end : callable, optional
        The ``clock`` time the last compile ended, or None (default :func:`compile_end`).
    """

    def __init__(
        self,
        label: str,
        total: int,
        stream: TextIO | None = None,
        interval_s: float = LINE_INTERVAL_S,
        clock: Callable[[], float] = time.monotonic,
        compile_clock: Callable[[], float] = compile_seconds,
        compile_end: Callable[[], float | None] = compile_end,
    ) -> None:
        self.label, self.total, self.done = label, total, 0
        self.stream = stream if stream is not None else sys.stderr
        self.interval_s, self.clock, self.compile_clock = interval_s, clock, compile_clock
        self.compile_end = compile_end
        self.start = self.last = clock()
        self.t0 = self.start  # the elapsed time counts from here
        self.reused = 0  # rows read back, not computed (counted as done, not in the pace)
        #: ``(clock, runs done, compile seconds)`` when the first run(s) finished
        self.first: tuple[float, int, float] | None = None

    def seconds_per_run(self) -> float:
        """The pace of the runs without the one-time start-up (see the module doc)."""
        now = self.clock()
        if self.first is not None and self.done > self.first[1]:
            t_first, done_first, compiled_first = self.first
            work = now - t_first - (self.compile_clock() - compiled_first)
            return max(0.0, work) / (self.done - done_first)
        begin = self.start
        ended = self.compile_end()
        if ended is not None and ended > begin:
            begin = ended  # imports, cache loads and the compile came before
        return max(0.0, now - begin) / max(1, self.done - self.reused)

    def line(self) -> str:
        """The current state as one line (done/total, share, elapsed, ETA)."""
        elapsed = self.clock() - self.t0
        share = self.done / self.total if self.total else 1.0
        text = f"{self.label}: {self.done}/{plural(self.total, 'run')} ({share:.0%}), "
        text += f"{_duration(elapsed)} elapsed"
        if self.reused < self.done < self.total:
            text += f", ETA {_duration(self.seconds_per_run() * (self.total - self.done))}"
        return text

    def advance(self, _row: Any = None) -> None:
        """Count one finished run; write a line if the interval has passed or all are done.

        A row marked :data:`REUSED` (a record read back, not computed) counts as done but
        stays out of the pace.
        """
        self.done += 1
        now = self.clock()
        if isinstance(_row, dict) and _row.get(REUSED):
            self.reused += 1
            self.start = now  # the pace starts after the records were read
        elif self.first is None or now - self.first[0] <= SAME_MOMENT_S:  # one batch's runs
            self.first = (self.first[0] if self.first else now, self.done, self.compile_clock())
        if now - self.last >= self.interval_s or self.done == self.total:
            self.last = now
            print(self.line(), file=self.stream, flush=True)


@contextlib.contextmanager
def _announcing() -> Iterator[None]:
    ANNOUNCING[0] += 1
    try:
        yield
    finally:
        ANNOUNCING[0] -= 1


@contextlib.contextmanager
def progress(label: str, total: int, enabled: bool = True) -> Iterator[Callable | None]:
    """Yield a callback to call once per finished run (None when ``enabled`` is False)."""
    if not enabled or total == 0:
        yield None
        return
    if not sys.stderr.isatty() or os.environ.get("CI"):
        with _announcing():
            yield LineProgress(label, total).advance
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    # rich's time left is the speed between finished runs: a compile before the first one
    # does not enter it
    with (
        _announcing(),
        Progress(
            "[progress.description]{task.description}",
            BarColumn(),
            MofNCompleteColumn(),
            TimeRemainingColumn(),
            transient=True,
        ) as bar,
    ):
        task = bar.add_task(label, total=total)
        yield lambda _row=None: bar.advance(task)
