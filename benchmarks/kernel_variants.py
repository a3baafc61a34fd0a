"""Measure candidate compiler settings of the kernel without touching the package.

Copies ``npmdm_cli`` into a temporary folder, rewrites every numba decorator of the copy
(``njit(cache=True, ...)`` in ``engine/``, ``models/`` and the ``kernel_function``
compiler of ``util/jit.py``), and times the benchmark workload in a fresh process
per variant (own ``NUMBA_CACHE_DIR``), best of ``--repeat``. Every variant's error signals
are compared with the unpatched copy's: ``identical`` means bit for bit.

Variants
--------
``error_model_numpy``
    ``error_model="numpy"`` on every compiled function: no ZeroDivisionError branch on
    every float division (the divisions are by Ts/substeps, m, v_s, ...). The kernel
    itself (``engine/``, ``models/plant.py``, the standalone kernel functions) has it
    since issue 10 item 1; the variant adds the rest of ``models/``.
``error_model_python``
    The kernel as before that: numba's default (Python) error model everywhere.
``fastmath``
    ``fastmath=True`` everywhere, for scale only: it is *not* a correct change, because it
    lets LLVM assume finite values (the kernel's ``math.isfinite`` divergence check may be
    folded away) and reorders arithmetic (results change).

The variants patch decorators by pattern, not source lines, so they follow the kernel as
it is edited (the source-line variants of the previous release, ``shared_stribeck`` and
``ring_index``, patched the old single-file ``kernel.py``; they gained at most 6 ns per
sample, see ``git log -- benchmarks/results.md``, and were dropped).

Run: ``python benchmarks/kernel_variants.py [--repeat 15] [--duration 1.0]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

PRESETS = ("pi_sfc", "new_mrac", "dfmrac", "dfmrac_un")

#: Each variant: ``(regex, replacement)`` applied to every ``.py`` file of the copy.
VARIANTS: dict[str, list[tuple[str, str]]] = {
    "baseline": [],
    "error_model_numpy": [
        (r"njit\(cache=True(?!, error_model)", 'njit(error_model="numpy", cache=True')
    ],
    "error_model_python": [(r', error_model="numpy"', "")],
    "fastmath": [(r"njit\(cache=True", "njit(fastmath=True, cache=True")],
}

_TIMER = r"""
import json, sys, time
import numpy as np
from npmdm_cli.bench import bench_config
from npmdm_cli.study.simulation import prepare, run
from npmdm_cli.models.plant import simulate_open_loop
presets, duration, repeat, out = sys.argv[1].split(","), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
cfg = bench_config(duration)
res, es = {}, {}
for p in presets:
    inp = prepare(cfg, next(c for c in cfg.controllers if c.label == p), 1)
    o = run(inp, trace_every=1)
    es[p] = run(inp).e
    best = 1e9
    for _ in range(repeat):
        t0 = time.perf_counter(); run(inp); best = min(best, time.perf_counter() - t0)
    res[p] = best / inp.n_steps * 1e9
pl, ts, sub = inp.kernel.plant, float(inp.kernel.run["ts"]), inp.substeps
u = np.ascontiguousarray(o.traces["u"])
simulate_open_loop(pl.x0, u, pl.pp, ts, sub)
best = 1e9
for _ in range(repeat):
    t0 = time.perf_counter(); simulate_open_loop(pl.x0, u, pl.pp, ts, sub)
    best = min(best, time.perf_counter() - t0)
res["plant_only"] = best / len(u) * 1e9
np.savez(out, **es)
import npmdm_cli
print(json.dumps(npmdm_cli.__file__))
print(json.dumps(res))
"""


def function_latency(n: int = 1_000_000, repeat: int = 7) -> dict[str, float]:
    """ns per call of the friction's pieces in a dependent chain (latency, as in RK4).

    Each loop feeds the result back into the next argument (``v = 1e-6 + 1e-9 f(v)``, so
    ``v`` stays at a typical velocity of the workload), as the RK4 stages do.
    """
    import math
    import time

    from numba import njit

    from npmdm_cli.models.friction import stribeck_force

    @njit
    def mul(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * v
        return v

    @njit
    def pow_(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * abs(v / 0.2) ** 0.2
        return v

    @njit
    def explog(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * math.exp(0.2 * math.log(abs(v) / 0.2))
        return v

    @njit
    def exp_(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * math.exp(-v)
        return v

    @njit
    def atan_(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * math.atan(120.0 * v)
        return v

    @njit
    def friction(n, v):
        for _ in range(n):
            v = 1e-6 + 1e-9 * stribeck_force(v, 2.5, 5.0, 1.0, 0.2, 0.2, 1, 120.0)
        return v

    out = {}
    for name, f in (("mul+add", mul), ("pow", pow_), ("exp(d*log)", explog), ("exp", exp_),
                    ("atan", atan_), ("stribeck_force", friction)):  # fmt: skip
        f(10, 1e-6)
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            f(n, 1e-6)
            best = min(best, time.perf_counter() - t0)
        out[name] = best / n * 1e9
    return out


def _package_dir() -> Path:
    import npmdm_cli

    return Path(npmdm_cli.__file__).resolve().parent


def apply(root: Path, patches: list[tuple[str, str]]) -> None:
    """Apply every ``(regex, replacement)`` to the copied package; each must match."""
    import re

    for pattern, new in patches:
        hits = 0
        for p in (root / "npmdm_cli").rglob("*.py"):
            text = p.read_text()
            patched, n = re.subn(pattern, new, text)
            if n:
                p.write_text(patched)
                hits += n
        if not hits:
            raise ValueError(f"patch matches nothing: {pattern!r}")


def measure(
    variants: list[str] | None = None,
    presets: tuple[str, ...] = PRESETS,
    duration_s: float = 1.0,
    repeat: int = 15,
    rounds: int = 2,
) -> dict[str, dict]:
    """ns per sample per preset (and the plant alone) for every variant; best of ``rounds``."""
    names = variants or list(VARIANTS)
    out: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="npmdm-variants-") as tmp:
        roots = {}
        for name in names:
            root = Path(tmp) / name
            shutil.copytree(_package_dir(), root / "npmdm_cli",
                            ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
            try:
                apply(root, VARIANTS[name])
            except ValueError as exc:
                out[name] = {"error": str(exc)}
                continue
            roots[name] = root
        for _ in range(rounds):  # rounds interleave the variants against load drift
            for name, root in roots.items():
                env = dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(root / "cache"))
                npz = root / "e.npz"
                proc = subprocess.run(
                    [sys.executable, "-c", _TIMER, ",".join(presets), str(duration_s),
                     str(repeat), str(npz)],
                    env=env, cwd=root, capture_output=True, text=True, check=True,
                )  # fmt: skip
                lines = proc.stdout.strip().splitlines()
                where = json.loads(lines[-2])
                if not where.startswith(str(root)):
                    raise RuntimeError(f"variant {name} imported {where}, not its copy")
                r = json.loads(lines[-1])
                old = out.get(name, {})
                out[name] = {k: min(v, old.get(k, np.inf)) for k, v in r.items()}
                out[name]["_npz"] = str(npz)
        base = np.load(out["baseline"]["_npz"]) if "baseline" in roots else None
        for name in roots:
            if base is not None:
                e = np.load(out[name]["_npz"])
                same = all(np.array_equal(e[p], base[p], equal_nan=True) for p in presets)
                diff = max(
                    float(np.nanmax(np.abs(e[p] - base[p])) / np.nanmax(np.abs(base[p])))
                    for p in presets
                )
                out[name]["identical"] = same
                out[name]["max_rel_diff"] = diff
            del out[name]["_npz"]
    return out


def markdown(res: dict[str, dict], presets: tuple[str, ...] = PRESETS) -> str:
    base = res.get("baseline", {})
    head = ["variant", *presets, "plant only", "identical results"]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(presets) + 1) + "---|"]
    for name, r in res.items():
        if "error" in r:
            lines.append(f"| {name} | {r['error']} |")
            continue
        cells = [name]
        for p in (*presets, "plant_only"):
            v = r[p]
            cells.append(
                f"{v:.0f}"
                if name == "baseline" or p not in base
                else f"{v:.0f} ({v - base[p]:+.0f})"
            )
        ident = r.get("identical")
        cells.append(
            "yes" if ident else f"no (max rel diff {r.get('max_rel_diff', float('nan')):.1e})"
        )
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--variant", action="append")
    a = ap.parse_args()
    lat = function_latency()
    print("latency per call (ns): " + ", ".join(f"{k} {v:.1f}" for k, v in lat.items()))
    res = measure(a.variant, PRESETS, a.duration, a.repeat, a.rounds)
    print("ns per sample (difference to baseline):")
    print(markdown(res))


if __name__ == "__main__":
    main()
