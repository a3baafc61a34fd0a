"""Peak memory of one long run without traces: does it grow with the duration?

Runs ``npmdm run`` on a one-controller sine config of ``--duration`` seconds at 10 kHz in a
fresh interpreter and reads its peak resident set (``ru_maxrss`` of the child) and the
memory the budget check of ``util.run_size.run_memory_bytes`` estimates for it. The
baseline is the same command on a 2 s run (interpreter, numpy, scipy, numba and the
compiled kernel): the run's own need is the difference.

    python benchmarks/long_run.py --duration 3600 --duration 300

prints one line per duration: samples, wall time, peak RSS, the run's own need and the
estimate.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CONFIG = """\
name: long_run
duration_s: {duration}
sample_time_s: 1.0e-4
sensor: {{noise_std_m: 1.0e-9}}
dob: {{kind: classical}}
controllers: [{controller}]
reference: {{kind: sine, amplitude_m: 1.0e-6, frequency_hz: 0.1}}
metrics: {{window_s: [1.0, null]}}
"""


def measure(duration: float, controller: str, work: Path) -> dict[str, float]:
    """One ``npmdm run`` in a child process: its peak RSS, wall time and the estimate."""
    cfg = work / f"long_{duration:g}.yaml"
    cfg.write_text(CONFIG.format(duration=duration, controller=controller))
    out = work / f"out_{duration:g}"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    code = (
        "import resource, sys\n"
        "from npmdm_cli.cli import main\n"
        "sys.argv = ['npmdm', *sys.argv[1:]]\n"
        "try:\n"
        "    main()\n"
        "except SystemExit as exc:\n"
        "    code = exc.code\n"
        "else:\n"
        "    code = 0\n"
        "print('MAXRSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
        "sys.exit(code)\n"
    )
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", code, "-q", "run", str(cfg), "--out", str(out), "--force"],
        env=env, capture_output=True, text=True, check=False,
    )  # fmt: skip
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"npmdm run failed ({proc.returncode}): {proc.stderr.strip()[-400:]}")
    rss_kib = next(
        int(line.split()[1]) for line in proc.stderr.splitlines() if line.startswith("MAXRSS")
    )
    sys.path.insert(0, str(ROOT))
    from npmdm_cli.util import run_size

    return {
        "duration_s": duration,
        "samples": duration / 1e-4,
        "wall_s": wall,
        "peak_rss_mb": rss_kib / 1024,
        "estimate_mb": run_size.run_memory_bytes(duration, 1e-4) / 2**20,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, action="append", help="seconds (repeatable)")
    ap.add_argument("--controller", default="dfmrac")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    durations = args.duration or [3600.0, 300.0]
    with tempfile.TemporaryDirectory() as tmp:
        base = measure(2.0, args.controller, Path(tmp))
        rows = [measure(d, args.controller, Path(tmp)) for d in durations]
    for r in rows:
        r["own_mb"] = r["peak_rss_mb"] - base["peak_rss_mb"]
        r["estimate_over_own"] = r["estimate_mb"] / r["own_mb"] if r["own_mb"] > 0 else float("nan")
    if args.json:
        print(json.dumps({"baseline": base, "runs": rows}, indent=1))
        return 0
    print(f"baseline (2 s run): peak RSS {base['peak_rss_mb']:.0f} MB")
    for r in rows:
        print(
            f"{r['duration_s']:g} s ({r['samples']:.3g} samples): {r['wall_s']:.1f} s wall, "
            f"peak RSS {r['peak_rss_mb']:.0f} MB, own {r['own_mb']:.0f} MB, "
            f"estimate {r['estimate_mb']:.0f} MB ({r['estimate_over_own']:.2f}x own)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
