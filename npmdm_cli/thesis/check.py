"""``npmdm reproduce --check`` / ``--update-expected``: the committed expectation.

The expectation is ``catalogue/expected/`` (linked as ``configs/expected/``): every
simulated cell must stay within :data:`CHECK_RTOL` of its expected value and every claim's
verdict must be unchanged; any difference is a regression.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

#: Relative tolerance of ``--check`` on each simulated value (the runs are deterministic;
#: the margin absorbs floating-point differences between machines and library versions).
CHECK_RTOL = 0.01
KEY = ["table", "row", "controller", "metric"]


def check(results_root: Path, expected_dir: Path, reproduced: pd.DataFrame) -> list[str]:
    """Differences from the committed expectation (empty list: no regression)."""
    problems: list[str] = []
    exp_path = expected_dir / "reproduction.csv"
    if exp_path.exists() and len(reproduced):
        exp = pd.read_csv(exp_path, dtype={"row": str})
        exp = exp[exp["experiment"].isin(reproduced["experiment"].unique())]
        # extra swept columns (a sensitivity study) tell apart runs that meet one published cell
        extra = [
            c
            for c in exp.columns
            if c in reproduced.columns and c not in ("published", "simulated", "ratio", *KEY)
        ]
        extra = [c for c in extra if c not in ("experiment", "row_value")]
        on = ["experiment", *KEY, *extra]
        merged = exp.merge(reproduced, on=on, how="left", suffixes=("_exp", ""))
        for _, r in merged.iterrows():
            a, b = r["simulated_exp"], r["simulated"]
            if not np.isfinite(b) or abs(b - a) > CHECK_RTOL * abs(a):
                problems.append(
                    f"{r['experiment']}: table {r['table']} {r['row']} {r['controller']} "
                    f"{r['metric']}: {b:.6g} (expected {a:.6g} +- {CHECK_RTOL:.0%})"
                )
    claims_exp = expected_dir / "claims.csv"
    claims_now = results_root / "claims.csv"
    if claims_exp.exists() and claims_now.exists():

        def verdicts(path: Path) -> dict[str, str]:
            holds = pd.read_csv(path).set_index("claim")["holds"]
            return {k: (str(v) if pd.notna(v) else "nan") for k, v in holds.items()}

        e, n = verdicts(claims_exp), verdicts(claims_now)
        for claim, verdict in e.items():
            got = n.get(claim, "missing")
            if got == "nan" or verdict == "nan":
                continue  # not evaluated in this (partial) reproduction
            if got != verdict:
                problems.append(f"claim changed: {claim!r}: holds={got} (expected {verdict})")
    return problems


def write_expected(
    expected_dir: Path, reproduced: pd.DataFrame, claims_path: Path, echo: Callable
) -> None:
    """``--update-expected``: the reproduction and the claims become the expectation."""
    expected_dir.mkdir(parents=True, exist_ok=True)
    reproduced.to_csv(expected_dir / "reproduction.csv", index=False, float_format="%.8g")
    pd.read_csv(claims_path).to_csv(expected_dir / "claims.csv", index=False)
    echo(f"expectation written to {expected_dir}")


def check_expected(
    results_root: Path, expected_dir: Path, reproduced: pd.DataFrame, echo: Callable
) -> bool:
    """``--check``: print each regression; True if there is none."""
    problems = check(results_root, expected_dir, reproduced)
    for p in problems:
        echo(f"regression: {p}")
    if not problems:
        echo(f"check: no regression against {expected_dir} (rtol {CHECK_RTOL:.0%})")
    return not problems
