"""Mutation check: apply each mutant of :mod:`tests.mutation.mutants` to a scratch copy of the
tree and run the tests that must catch it.

Usage (from the checkout)::

    python -m tests.mutation.run [--jobs 2] [--full] [--only M1,M6] [--keep]

Every named test is first run on the unmutated copies (they must pass there, else a kill
would mean nothing). Then each mutant is applied to its worker's copy, its tests run with
``pytest -x``, and the copy is restored. The table printed at the end gives, per mutant, the
test that failed first (the killing test) and the wall time. Exit code 0 when every mutant
is killed, 1 when one survives, 2 when a mutant's snippet is not found in the source (the
message names the mutant) or a test fails on the unmutated tree.

Each worker owns one copy (:data:`COPIED`: the package, tests, benchmarks, configs, research,
``pyproject.toml``) with its own ``XDG_CACHE_HOME`` and ``NUMBA_CACHE_DIR``; a mutant of
compiled code (``jit``) gets an empty numba cache of its own, so the kernel is compiled from
the mutated source. ``full`` mutants (minutes each) run only with ``--full``.
"""

from __future__ import annotations

import argparse
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from tests.mutation.mutants import DEFERRED, MUTANTS, Mutant

ROOT = Path(__file__).resolve().parents[2]
#: What a worker copies: the package, the tests and what they read (the shipped band is checked
#: against its cross-validation record in research/calibrations).
COPIED = ("npmdm_cli", "tests", "benchmarks", "configs", "research", "pyproject.toml")
TIMEOUT_S = 900
RUNNING: set[subprocess.Popen] = set()  # the pytest children, ended with the check


@dataclass
class Result:
    mutant: Mutant
    killed_by: str  # the failing test id, "" if it survived
    seconds: float  # wall time
    cpu: float  # CPU time of the pytest process


def check_snippets(mutants: list[Mutant]) -> list[str]:
    """One line per mutant whose snippet does not occur exactly once in its file."""
    problems = []
    for m in mutants:
        path = ROOT / "npmdm_cli" / m.file
        if not path.is_file():
            problems.append(f"mutant {m.name}: npmdm_cli/{m.file} does not exist")
            continue
        count = path.read_text().count(m.old)
        if count != 1:
            problems.append(
                f"mutant {m.name}: snippet found {count} times in npmdm_cli/{m.file} "
                f"(need exactly 1): {m.old!r}"
            )
    return problems


def make_copy(dest: Path) -> None:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache")
    dest.mkdir(parents=True)
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.is_file():
            shutil.copy2(src, dest / name)


def pytest(tree: Path, tests: tuple[str, ...], numba_cache: Path) -> tuple[int, str, float]:
    """Run ``tests`` in ``tree``: exit code (-1 on timeout), output, CPU seconds used."""
    env = dict(os.environ)
    env.update(
        PYTHONPATH=str(tree),
        NUMBA_CACHE_DIR=str(numba_cache),
        XDG_CACHE_HOME=str(tree / ".cache"),
        NUMBA_NUM_THREADS="1",
        OMP_NUM_THREADS="1",
    )
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-rf", "-p", "no:cacheprovider", *tests]
    with tempfile.TemporaryFile("w+") as log:
        proc = subprocess.Popen(cmd, cwd=tree, env=env, stdout=log, stderr=subprocess.STDOUT)
        RUNNING.add(proc)
        timer = threading.Timer(TIMEOUT_S, proc.kill)
        timer.start()
        # os.wait4 rather than proc.wait: it also returns the child's resource usage, and the
        # CPU time is the figure that does not depend on what else the machine runs
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        timed_out = not timer.is_alive()
        timer.cancel()
        RUNNING.discard(proc)
        log.seek(0)
        out = log.read()
    rc = -1 if timed_out else proc.returncode
    return rc, out, usage.ru_utime + usage.ru_stime


def first_failure(output: str) -> str:
    found = re.search(r"^(?:FAILED|ERROR) (\S+)", output, re.MULTILINE)
    return found.group(1) if found else ""


def worker(index: int, tree: Path, jobs: queue.Queue, results: list, lock) -> None:
    warm = tree / ".numba-warm"
    while True:
        try:
            kind, item = jobs.get_nowait()
        except queue.Empty:
            return
        if kind == "baseline":
            t0 = time.perf_counter()
            rc, out, _ = pytest(tree, item, warm)
            with lock:
                results.append(("baseline", item, rc, out, time.perf_counter() - t0))
            continue
        m: Mutant = item
        path = tree / "npmdm_cli" / m.file
        pristine = ROOT / "npmdm_cli" / m.file
        cache = tree / f".numba-{m.name}" if m.jit else warm
        t0 = time.perf_counter()
        path.write_text(pristine.read_text().replace(m.old, m.new, 1))
        try:
            rc, out, cpu = pytest(tree, m.tests, cache)
        finally:
            shutil.copy2(pristine, path)
            if m.jit:
                shutil.rmtree(cache, ignore_errors=True)
        seconds = time.perf_counter() - t0
        if rc == 0:
            killed = ""
        elif rc == -1:
            killed = "(timeout)"
        else:
            killed = first_failure(out) or f"(pytest exit {rc})"
        with lock:
            results.append(("mutant", Result(m, killed, seconds, cpu), rc, out, seconds))
        print(f"  {m.name:<12} {'killed by ' + killed if killed else 'SURVIVED'} "
              f"({seconds:.0f} s wall, {cpu:.0f} s CPU)", flush=True)  # fmt: skip


def run_phase(trees: list[Path], items: list[tuple[str, object]]) -> list:
    jobs: queue.Queue = queue.Queue()
    for it in items:
        jobs.put(it)
    results: list = []
    lock = threading.Lock()
    threads = [
        threading.Thread(target=worker, args=(i, t, jobs, results, lock))
        for i, t in enumerate(trees)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def table(results: list[Result]) -> str:
    lines = [
        "| mutant | what it does | killed by | wall (s) | CPU (s) |",
        "|---|---|---|---|---|",
    ]
    for r in sorted(results, key=lambda r: [m.name for m in MUTANTS].index(r.mutant.name)):
        killed = f"`{r.killed_by}`" if r.killed_by else "**SURVIVED**"
        lines.append(
            f"| {r.mutant.name} | {r.mutant.what} | {killed} | {r.seconds:.0f} | {r.cpu:.0f} |"
        )
    for name, what in DEFERRED:
        lines.append(f"| {name} | {what} | (not run here) | | |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.mutation.run", description=__doc__)
    parser.add_argument("--jobs", type=int, default=2, help="worker copies run in parallel")
    parser.add_argument("--full", action="store_true", help="also the mutants marked full")
    parser.add_argument("--only", default="", help="comma-separated mutant names")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copies")
    args = parser.parse_args(argv)

    mutants = [m for m in MUTANTS if args.full or not m.full]
    if args.only:
        wanted = set(args.only.split(","))
        unknown = wanted - {m.name for m in MUTANTS}
        if unknown:
            print(f"error: unknown mutant(s) {sorted(unknown)}", file=sys.stderr)
            return 2
        mutants = [m for m in MUTANTS if m.name in wanted]
    skipped = [m.name for m in MUTANTS if m.full and m not in mutants and not args.only]
    if skipped:
        print(f"not run (need --full, minutes each): {', '.join(skipped)}")
    problems = check_snippets(mutants)
    if problems:
        for p in problems:
            print(f"error: {p}", file=sys.stderr)
        return 2

    def stop(signum, _frame):  # end the children and remove the copies (finally below)
        for proc in list(RUNNING):
            proc.kill()
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)
    t_start = time.perf_counter()
    scratch = Path(tempfile.mkdtemp(prefix="npmdm-mutation-"))
    try:
        trees = [scratch / f"w{i}" for i in range(max(1, args.jobs))]
        for t in trees:
            make_copy(t)
        # the baseline: every named test passes on the unmutated tree (split over the workers)
        ids = list(dict.fromkeys(t for m in mutants for t in m.tests))
        chunks = [tuple(ids[i :: len(trees)]) for i in range(len(trees))]
        print(f"baseline: {len(ids)} test ids on {len(trees)} unmutated copies", flush=True)
        base = run_phase(trees, [("baseline", c) for c in chunks if c])
        bad = [(item, out) for _, item, rc, out, _ in base if rc != 0]
        if bad:
            for item, out in bad:
                print(f"error: a test fails on the unmutated tree: {first_failure(out) or item}",
                      file=sys.stderr)  # fmt: skip
                print(out[-3000:], file=sys.stderr)
            return 2
        print(f"baseline passed ({time.perf_counter() - t_start:.0f} s)", flush=True)
        # the mutants, the compiled ones (slow) first so that the queue ends on short ones
        order = sorted(mutants, key=lambda m: not m.jit)
        done = run_phase(trees, [("mutant", m) for m in order])
    finally:
        if args.keep:
            print(f"scratch copies kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    results = [r for kind, r, *_ in done if kind == "mutant"]
    print()
    print(table(results))
    survivors = [r.mutant.name for r in results if not r.killed_by]
    total = time.perf_counter() - t_start
    cpu = sum(r.cpu for r in results)
    print(
        f"\n{len(results) - len(survivors)} of {len(results)} mutants killed in {total:.0f} s "
        f"wall ({cpu:.0f} s CPU in the mutant runs)"
    )
    if survivors:
        print(f"SURVIVED: {', '.join(survivors)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
