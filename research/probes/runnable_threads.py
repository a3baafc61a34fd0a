"""Run a command and sample its process tree: how many of its threads want a core.

Usage: ``python research/probes/runnable_threads.py CMD ...`` (for instance ``python -m
npmdm_cli.cli reproduce --jobs 2 --results DIR``, or ``reproduce_events.py``). Every 20 ms it
counts the threads in state R (running or waiting for a core) of the command and all its
descendants, and prints to stderr the wall time, the "own idle" time (core-seconds during
which fewer than two of the command's threads wanted a core: a core the command left idle,
whatever else the machine ran) and, per half second, the mean number of runnable threads
capped at 2. On a shared machine the wall time follows the load; the own idle much less.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time


def _tree(root: int) -> list[int]:
    kids: dict[int, list[int]] = {}
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                with open(f"/proc/{p}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            kids.setdefault(int(fields[1]), []).append(int(p))
    out, stack = [], [root]
    while stack:
        q = stack.pop()
        out.append(q)
        stack += kids.get(q, [])
    return out


def _runnable(root: int) -> int:
    n = 0
    for p in _tree(root):
        try:
            for t in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{t}/stat") as f:
                    n += f.read().rsplit(")", 1)[1].split()[0] == "R"
        except OSError:
            pass
    return n


def main(cmd: list[str], cores: int = 2) -> None:
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd)
    samples = []
    while proc.poll() is None:
        samples.append((time.perf_counter() - t0, _runnable(proc.pid)))
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    idle, bins = 0.0, {}
    for (t, r), (t2, _) in zip(samples, samples[1:], strict=False):
        idle += (t2 - t) * max(0, cores - min(r, cores))
        bins.setdefault(int(t * 2), []).append(min(r, cores))
    print(f"wall {wall:.2f} s; own idle {idle:.2f} core-s; samples {len(samples)}", file=sys.stderr)
    line = " ".join(f"{b / 2:5.1f}:{sum(v) / len(v):.1f}" for b, v in sorted(bins.items()))
    print(line, file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
