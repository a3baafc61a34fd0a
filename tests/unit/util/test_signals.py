"""The signal behind an interruption: the exit code ``128 + signum`` of calibrate and tune."""

from __future__ import annotations

import signal

from npmdm_cli.util.signals import interrupting_signal


class _Term(KeyboardInterrupt):
    def __init__(self, signum: int) -> None:
        super().__init__("SIGTERM")
        self.signum = signum


def test_a_signum_in_the_chain_wins_over_sigint():
    try:
        try:
            raise _Term(signal.SIGTERM)
        except KeyboardInterrupt as inner:
            raise RuntimeError("a worker failed") from inner
    except RuntimeError as outer:
        assert interrupting_signal(outer) == signal.SIGTERM
    try:
        try:
            raise _Term(signal.SIGTERM)
        except KeyboardInterrupt:
            raise ValueError("while unwinding") from None  # context kept, cause suppressed
    except ValueError as outer:
        assert outer.__cause__ is None
        assert interrupting_signal(outer) == signal.SIGTERM


def test_ctrl_c_and_no_exception_are_sigint():
    assert interrupting_signal(KeyboardInterrupt()) == signal.SIGINT
    assert interrupting_signal(_Term(0)) == signal.SIGINT  # a zero signum names none
    assert interrupting_signal(None) == signal.SIGINT


def test_a_cyclic_chain_ends():
    a, b = RuntimeError("a"), RuntimeError("b")
    a.__context__, b.__context__ = b, a
    assert interrupting_signal(a) == signal.SIGINT
