"""``npmdm`` with the stages of ``reproduce`` logged: ``EV <s> <pid> <event>`` on stderr.

Usage: ``python research/probes/reproduce_events.py reproduce --jobs 2 --results DIR``
(any ``npmdm`` arguments). Logs, with the time since start (monotonic, so parent and child
agree) and the process id: each experiment's runs (``+runs``/``-runs``, the parent), the
report child's warm-up and each experiment's tables (``+prep``/``-prep``, the child, when
it is handed over), the reproduction table and the catalogue page, and at the end the CPU
time of the parent, of the child and of the child's figure workers. Combine with
``runnable_threads.py`` to see which stage leaves a core idle.
"""

from __future__ import annotations

import os
import resource
import sys
import time

T0 = time.monotonic()


def ev(msg: str) -> None:
    os.write(2, f"EV {time.monotonic() - T0:7.3f} {os.getpid()} {msg}\n".encode())


def _cpu(who: int) -> float:
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def _wrap(module, name: str, tag: str) -> None:
    inner = getattr(module, name)

    def logged(*args, **kwargs):
        what = os.path.basename(str(args[0])) if args else ""
        ev(f"+{tag} {what}")
        try:
            return inner(*args, **kwargs)
        finally:
            ev(f"-{tag} {what}")

    setattr(module, name, logged)


def main() -> None:
    import npmdm_cli.report.background as B
    import npmdm_cli.thesis.reproduce as RP
    import npmdm_cli.thesis.runs as R

    _wrap(R, "run_experiment", "runs")
    _wrap(B, "report_stages", "prep")
    _wrap(B, "_warm", "warm")
    _wrap(RP, "report_catalogue", "catalogue")
    _wrap(RP, "write_reproduction", "gather")
    serve = B._serve

    def logged_serve(*args, **kwargs):
        try:
            return serve(*args, **kwargs)
        finally:
            ev(f"child {_cpu(resource.RUSAGE_SELF):.2f} CPU-s, workers "
               f"{_cpu(resource.RUSAGE_CHILDREN):.2f} CPU-s")  # fmt: skip

    B._serve = logged_serve  # looked up when the child is started
    ev("start")
    sys.argv = ["npmdm", *sys.argv[1:]]
    from npmdm_cli.cli import main as npmdm

    try:
        npmdm()
    finally:
        ev(f"end: parent {_cpu(resource.RUSAGE_SELF):.2f} CPU-s, children (child and workers) "
           f"{_cpu(resource.RUSAGE_CHILDREN):.2f} CPU-s")  # fmt: skip


if __name__ == "__main__":
    main()
