"""``npmdm tune CONFIG --check``: the tuning's comparison against its committed expectation.

A tuning is deterministic (the seeds of every start and of every row's noise are fixed), so
re-running a shipped example must give the table its documentation quotes. The expectation
is ``expected/<config stem>.csv`` beside the config (``configs/tune/expected/``), written by
``--update-expected``; ``--check`` compares every baseline and tuned value with it at
:data:`CHECK_RTOL` and fails on a row that drifted, appeared or went missing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

#: Relative tolerance of ``--check`` (as ``npmdm reproduce --check`` and ``calibrate --check``).
CHECK_RTOL = 0.01
KEY = ["group", "scenario", "model", "metric"]
VALUES = ["baseline", "tuned"]


def expected_path(config: Path) -> Path:
    """Where the expectation of the tuning config ``config`` lives."""
    return Path(config).parent / "expected" / f"{Path(config).stem}.csv"


def drift(found: pd.DataFrame, expected: pd.DataFrame, rtol: float = CHECK_RTOL) -> list[str]:
    """One line per row of ``found`` off ``expected`` (by :data:`KEY`), or in one only."""
    both = found.merge(expected, on=KEY, how="outer", suffixes=("", "_expected"), indicator="side")
    lines = []
    for r in both.itertuples(index=False):
        where = " / ".join(str(getattr(r, k)) for k in KEY)
        if r.side != "both":
            side = "this run" if r.side == "left_only" else "the expectation"
            lines.append(f"{where}: only in {side}")
            continue
        for col in VALUES:
            a, b = float(getattr(r, col)), float(getattr(r, f"{col}_expected"))
            same = (np.isnan(a) and np.isnan(b)) or np.isclose(a, b, rtol=rtol, atol=0.0)
            if not same:
                lines.append(f"{where}: {col} {a:.6g} against {b:.6g} expected")
    return lines


def check(config: Path, out_dir: Path, echo=print) -> int:
    """0 if ``out_dir/comparison.csv`` matches the expectation of ``config``, 1 if not."""
    path = expected_path(config)
    if not path.is_file():
        echo(f"{path}: no expectation (write it with npmdm tune {config} --update-expected)")
        return 1
    found = pd.read_csv(Path(out_dir) / "comparison.csv")
    lines = drift(found, pd.read_csv(path))
    for line in lines:
        echo(f"  drift: {line}")
    echo(
        f"{Path(config).stem}: {'no drift' if not lines else f'{len(lines)} values drifted'} "
        f"against {path} (rtol {CHECK_RTOL:.0%})"
    )
    return 1 if lines else 0


def update_expected(config: Path, out_dir: Path, echo=print) -> Path:
    """Write ``out_dir/comparison.csv``'s key and values as the expectation of ``config``."""
    path = expected_path(config)
    path.parent.mkdir(parents=True, exist_ok=True)
    frame = pd.read_csv(Path(out_dir) / "comparison.csv")[KEY + VALUES]
    frame.to_csv(path, index=False, float_format="%.8g")
    echo(f"-> {path}")
    return path
