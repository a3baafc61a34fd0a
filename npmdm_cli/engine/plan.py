"""Which specialisation of the compiled loop a run takes (:func:`npmdm_cli.engine.loop.advance`).

The thesis's loop is compiled without the code its runs never execute: the robust laws
(each law module with ``ROBUST = True``: :data:`ROBUST_CODES`) and the scenario's
scheduled plant changes and sensor dropout. A run that uses any of them takes the full loop
(:func:`full_loop`). A matrix that mixes robust and thesis laws would compile both loops;
the runner says beforehand which laws its runs use (:func:`expect`), and once a robust law
is expected every run of this process takes the full loop: one compile. A scenario's events
are the same for every run of a matrix unless swept. (The observer stays in both loops: its
branches cost no measurable compile, and observer and differentiator runs share matrices.)
The results are the same in either loop, bit for bit (the full loop's extra branches are not
taken by the other runs). Light: the runner calls it without loading numba.
"""

from __future__ import annotations

from collections.abc import Iterable

from npmdm_cli.control.laws import MODULES

__all__ = ["ROBUST_CODES", "expect", "full_loop", "robust_loop"]

#: the laws whose code a loop compiles only for their runs (or after :func:`expect`): the
#: codes of the registered law modules with ``ROBUST = True``
ROBUST_CODES = frozenset(m.CODE for m in MODULES if m.ROBUST)

_EXPECTED = [False]  # a robust law is expected in this process (kept once set)


def expect(laws: Iterable[int]) -> None:
    """Note the law codes of the runs ahead: with a robust one, every run takes its loop."""
    _EXPECTED[0] = _EXPECTED[0] or any(int(code) in ROBUST_CODES for code in laws)


def robust_loop(law: int) -> bool:
    """True when a run of law code ``law`` takes the loop with the robust laws."""
    return _EXPECTED[0] or int(law) in ROBUST_CODES


def full_loop(law: int, events: bool) -> bool:
    """True when a run takes the full loop: law code ``law`` takes the robust laws' loop
    (:func:`robust_loop`), or the run has scenario events or a dropout (``events``)."""
    return robust_loop(law) or bool(events)
