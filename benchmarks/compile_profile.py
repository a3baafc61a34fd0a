"""Where a cold compile goes: numba's compile events per function, nested, in CPU seconds.

Run from the repository root, on an empty numba cache (else nothing compiles)::

    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py \
        run configs/sine_sweep.yaml --jobs 1 -q --out $(mktemp -d)

The arguments are an ``npmdm`` command line, run in this process. numba fires a
``numba:compile`` event around every function it compiles (a callee compiles inside its
caller's event); each is timed with ``time.process_time``. Printed to stderr: the whole
process's CPU seconds, the compile tree (inclusive seconds, callees indented, parts of at
least 0.1 s), then every function's inclusive and own seconds and compile count.
"""

from __future__ import annotations

import collections
import sys
import time
from typing import Any

from numba.core import event

MIN_S = 0.1


def _name(ev: Any) -> str:
    fn = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
    return f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', '?')}"


class _Listener(event.Listener):
    def __init__(self) -> None:
        self.stack: list[list[Any]] = []
        self.tree: list[tuple[int, str, float]] = []
        self.incl: collections.Counter[str] = collections.Counter()
        self.own: collections.Counter[str] = collections.Counter()
        self.count: collections.Counter[str] = collections.Counter()

    def on_start(self, ev: Any) -> None:
        self.stack.append([_name(ev), time.process_time(), 0.0])

    def on_end(self, ev: Any) -> None:
        name, t0, children = self.stack.pop()
        took = time.process_time() - t0
        self.incl[name] += took
        self.own[name] += took - children
        self.count[name] += 1
        if self.stack:
            self.stack[-1][2] += took
        self.tree.append((len(self.stack), name, took))


def main() -> None:
    listener = _Listener()
    event.register("numba:compile", listener)
    from npmdm_cli.cli import main as npmdm

    t0 = time.process_time()
    sys.argv = ["npmdm", *sys.argv[1:]]
    try:
        npmdm()
    except SystemExit:
        pass
    err = sys.stderr
    print(f"process CPU {time.process_time() - t0:.2f} s; compiles (inclusive s):", file=err)
    for depth, name, took in reversed(listener.tree):  # a caller before its callees
        if took >= MIN_S:
            print(f"{'  ' * depth}{took:6.2f} {name}", file=err)
    print("inclusive    own  count  function", file=err)
    for name, took in listener.incl.most_common():
        if took >= MIN_S:
            print(
                f"{took:9.2f} {listener.own[name]:6.2f} {listener.count[name]:6d}  {name}", file=err
            )


if __name__ == "__main__":
    main()
