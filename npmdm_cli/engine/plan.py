"""Which specialisation of the compiled loop a run takes (:func:`npmdm_cli.engine.loop.advance`).

The loop of the thesis's laws is compiled without the four robust laws (sigma,
e-modification, projection, dead zone: :data:`ROBUST_CODES`); a run of one of them takes the
loop with them. A matrix that mixes the two kinds would compile both loops; the runner says
beforehand which laws its runs use (:func:`expect`), and once a robust law is expected every
run of this process takes the loop with them: one compile. The results are the same in
either loop, bit for bit (the robust branches are not taken by the other laws). Light: the
runner calls it without loading numba.
"""

from __future__ import annotations

from collections.abc import Iterable

from npmdm_cli.control.laws import dead_zone, e_mod, projection, sigma

__all__ = ["ROBUST_CODES", "expect", "robust_loop"]

#: the laws whose code a loop compiles only for their runs (or after :func:`expect`)
ROBUST_CODES = frozenset((sigma.CODE, e_mod.CODE, projection.CODE, dead_zone.CODE))

_EXPECTED = [False]  # a robust law is expected in this process (kept once set)


def expect(laws: Iterable[int]) -> None:
    """Note the law codes of the runs ahead: with a robust one, every run takes its loop."""
    _EXPECTED[0] = _EXPECTED[0] or any(int(code) in ROBUST_CODES for code in laws)


def robust_loop(law: int) -> bool:
    """True when a run of law code ``law`` takes the loop with the robust laws."""
    return _EXPECTED[0] or int(law) in ROBUST_CODES
