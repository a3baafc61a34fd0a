"""Forking workers without losing a Ctrl-C: ``signals_held``."""

from __future__ import annotations

import os
import signal
import time

import pytest

from npmdm_cli.util.workers import signals_held


def test_a_signal_inside_the_block_is_delivered_as_it_ends():
    got: list[int] = []

    def handler(signum, frame):
        got.append(signum)

    old = signal.signal(signal.SIGTERM, handler)
    try:
        with signals_held():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            assert got == []  # held: no handler runs where a fork could swallow it
        deadline = time.monotonic() + 2.0
        while not got and time.monotonic() < deadline:
            time.sleep(0.01)
        assert got == [signal.SIGTERM]  # once, by the handler that was set before
        assert signal.getsignal(signal.SIGTERM) is handler  # the handler before the block is back
    finally:
        signal.signal(signal.SIGTERM, old)


def test_a_held_ctrl_c_raises_after_the_block():
    reached = False
    with pytest.raises(KeyboardInterrupt):
        with signals_held():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)  # recorded, not raised: the block runs to its end
            reached = True
    assert reached
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
