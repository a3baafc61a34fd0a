"""``npmdm reproduce --check`` / ``--update-expected``: the committed expectation.

The expectation is ``catalogue/expected/`` (linked as ``configs/expected/``). ``--check``
cannot pass by accident: a missing or empty expectation is a regression, and so are a cell
of the run that the expectation lacks (or the reverse, for the experiments that ran), an
expected value that is not finite, a simulated value more than :data:`CHECK_RTOL` from its
expected value, and a claim whose verdicts (``holds``, ``at_least``) or whose published and
simulated figures (every number in them, within :data:`CHECK_RTOL`) changed.
``--update-expected`` rewrites only the rows that changed and prints each change.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

#: Relative tolerance of ``--check`` on each simulated value (the runs are deterministic;
#: the margin absorbs floating-point differences between machines and library versions).
CHECK_RTOL = 0.01
KEY = ["table", "row", "controller", "metric"]
#: Columns of a claim compared as verdicts and as figures.
CLAIM_VERDICTS = ("holds", "at_least")
CLAIM_FIGURES = ("published", "simulated")
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _cell_key(exp: pd.DataFrame, reproduced: pd.DataFrame) -> list[str]:
    """The columns that name a cell: experiment, table, row, controller, metric and any
    extra swept key (a sensitivity study) that tells apart runs meeting one published cell."""
    extra = [
        c
        for c in exp.columns
        if c in reproduced.columns
        and c not in ("published", "simulated", "ratio", "experiment", "row_value", *KEY)
    ]
    return ["experiment", *KEY, *extra]


def _label(r: pd.Series) -> str:
    return f"{r['experiment']}: table {r['table']} {r['row']} {r['controller']} {r['metric']}"


def check_cells(expected: pd.DataFrame, reproduced: pd.DataFrame) -> list[str]:
    """Cell problems of the experiments in ``reproduced`` against ``expected``."""
    problems: list[str] = []
    exp = expected[expected["experiment"].isin(reproduced["experiment"].unique())]
    on = _cell_key(exp, reproduced)
    merged = exp.merge(
        reproduced, on=on, how="outer", suffixes=("_exp", ""), indicator=True
    ).sort_values(on, kind="stable")
    for _, r in merged.iterrows():
        if r["_merge"] == "right_only":
            problems.append(f"{_label(r)}: in the run, not in the expectation")
            continue
        if r["_merge"] == "left_only":
            problems.append(f"{_label(r)}: expected, not in the run")
            continue
        a, b = float(r["simulated_exp"]), float(r["simulated"])
        if not math.isfinite(a):
            problems.append(f"{_label(r)}: expected value is {a} (not a number to check)")
        elif not math.isfinite(b) or abs(b - a) > CHECK_RTOL * abs(a):
            problems.append(f"{_label(r)}: {b:.6g} (expected {a:.6g} +- {CHECK_RTOL:.0%})")
    return problems


def numbers(text: object) -> list[float]:
    """Every number written in a claim's figure (``"max +37.3 %, RMSE +4.3 %"`` -> 2)."""
    if isinstance(text, float | int) and not isinstance(text, bool):
        return [float(text)]
    return [float(x) for x in _NUMBER.findall(str(text))]


def _same_figure(a: object, b: object) -> bool:
    na, nb = numbers(a), numbers(b)
    if len(na) != len(nb):
        return False
    if not na:
        return str(a).strip() == str(b).strip()
    return all(
        math.isfinite(x) and math.isfinite(y) and abs(y - x) <= CHECK_RTOL * max(abs(x), 1e-9)
        for x, y in zip(na, nb, strict=True)
    )


def _text(v: object) -> str:
    return "nan" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)


def check_claims(expected: pd.DataFrame, now: pd.DataFrame) -> list[str]:
    """Claim problems: verdicts and figures of every claim evaluated in ``now``."""
    problems: list[str] = []
    exp, cur = expected.set_index("claim"), now.set_index("claim")
    for claim in cur.index.difference(exp.index):
        problems.append(f"claim {claim!r}: in the run, not in the expectation")
    for claim, e in exp.iterrows():
        if claim not in cur.index:
            problems.append(f"claim {claim!r}: expected, not in the run")
            continue
        n = cur.loc[claim]
        if _text(n["holds"]) == "nan":
            continue  # not evaluated in this (partial) reproduction
        if _text(e["holds"]) == "nan":
            problems.append(f"claim {claim!r}: expected verdict is empty (not a verdict)")
            continue
        for col in CLAIM_VERDICTS:
            if col in exp.columns and _text(n.get(col)) != _text(e[col]):
                problems.append(
                    f"claim changed: {claim!r}: {col}={_text(n.get(col))} "
                    f"(expected {_text(e[col])})"
                )
        for col in CLAIM_FIGURES:
            if not _same_figure(e[col], n[col]):
                problems.append(
                    f"claim {claim!r}: {col} {n[col]} (expected {e[col]} +- {CHECK_RTOL:.0%})"
                )
    return problems


def _read(path: Path) -> pd.DataFrame | None:
    """A committed CSV, or None if it is missing or holds no row."""
    if not path.is_file() or path.stat().st_size == 0:
        return None
    try:
        frame = pd.read_csv(path, dtype={"row": str})
    except (pd.errors.EmptyDataError, pd.errors.ParserError):
        return None
    return None if frame.empty else frame


def check(results_root: Path, expected_dir: Path, reproduced: pd.DataFrame) -> list[str]:
    """Differences from the committed expectation (empty list: no regression)."""
    problems: list[str] = []
    exp_path, claims_exp = expected_dir / "reproduction.csv", expected_dir / "claims.csv"
    expected = _read(exp_path)
    if expected is None:
        return [f"no expectation in {exp_path} (missing or empty; see --update-expected)"]
    problems += check_cells(expected, reproduced)
    claims_now = results_root / "claims.csv"
    exp_claims = _read(claims_exp)
    if exp_claims is None:
        problems.append(f"no expectation in {claims_exp} (missing or empty)")
    elif claims_now.is_file():
        problems += check_claims(exp_claims, pd.read_csv(claims_now))
    else:
        problems.append(f"{claims_now}: missing (the claims were not evaluated)")
    return problems


def _merged_expectation(
    old: pd.DataFrame | None, new: pd.DataFrame, on: list[str], ran: set[str] | None
) -> tuple[pd.DataFrame, list[str]]:
    """``old`` with the rows of ``new`` that changed; the lines saying what changed.

    ``ran`` names the experiments of a partial reproduction: the others keep their rows.
    A row counts as changed when a value's ``%.8g`` text differs (the written precision).
    """
    if old is None:
        return new, [f"+ {len(new)} rows (no expectation before)"]
    keep = old.iloc[0:0] if ran is None else old[~old["experiment"].isin(ran)]
    mine = old if ran is None else old[old["experiment"].isin(ran)]
    a = mine.set_index(on)
    b = new.set_index(on)
    lines = [f"- {k}" for k in a.index.difference(b.index)]
    lines += [f"+ {k}" for k in b.index.difference(a.index)]
    rows = []
    for k in b.index:
        if k in a.index:
            before, after = a.loc[[k]].iloc[0], b.loc[[k]].iloc[0]
            diff = [
                f"{c}: {_fmt(before.get(c))} -> {_fmt(after[c])}"
                for c in b.columns
                if _fmt(before.get(c)) != _fmt(after[c])
            ]
            if diff:
                lines.append(f"~ {k}: " + "; ".join(diff))
            else:
                after = before  # unchanged: the committed text stays as it is
            rows.append(after.rename(k))
        else:
            rows.append(b.loc[[k]].iloc[0].rename(k))
    updated = pd.DataFrame(rows)
    updated.index = (
        pd.MultiIndex.from_tuples(updated.index, names=on)
        if len(on) > 1
        else (pd.Index(updated.index, name=on[0]))
    )
    out = pd.concat([keep, updated.reset_index()], ignore_index=True)
    return out[list(new.columns)], lines


def _fmt(v: object) -> str:
    if isinstance(v, float | np.floating):
        return "nan" if math.isnan(v) else f"{v:.8g}"
    return _text(v)


def write_expected(
    expected_dir: Path,
    reproduced: pd.DataFrame,
    claims_path: Path,
    echo: Callable,
    ran: set[str] | None = None,
) -> list[str]:
    """``--update-expected``: rewrite the rows of the expectation that changed.

    ``ran`` names the experiments of a partial reproduction (``--only``); the expectation of
    the others is kept. Prints one line per changed, added or removed row and writes a file
    only when something in it changed. Returns the printed lines.
    """
    expected_dir.mkdir(parents=True, exist_ok=True)
    exp_path, claims_exp = expected_dir / "reproduction.csv", expected_dir / "claims.csv"
    printed: list[str] = []
    old = _read(exp_path)
    on = _cell_key(old if old is not None else reproduced, reproduced)
    cells, lines = _merged_expectation(old, reproduced, on, ran)
    claims_new = pd.read_csv(claims_path)
    old_claims = _read(claims_exp)
    if old_claims is not None and ran is not None:
        # a claim not evaluated in a partial run keeps its committed row
        evaluated = set(claims_new.loc[claims_new["holds"].notna(), "claim"])
        claims_new = pd.concat(
            [old_claims[~old_claims["claim"].isin(evaluated)].reindex(columns=claims_new.columns),
             claims_new[claims_new["claim"].isin(evaluated)]],
            ignore_index=True,
        )  # fmt: skip
        order = {c: i for i, c in enumerate(old_claims["claim"])}
        claims_new = claims_new.sort_values(
            "claim", key=lambda s: s.map(lambda c: order.get(c, len(order))), kind="stable"
        ).reset_index(drop=True)
    claims, claim_lines = _merged_expectation(
        None if old_claims is None else old_claims.assign(experiment=""),
        claims_new.assign(experiment=""),
        ["claim"],
        None,
    )
    claims = claims.drop(columns="experiment")
    for name, frame, changes, fmt in (
        ("reproduction.csv", cells, lines, "%.8g"),
        ("claims.csv", claims, claim_lines, None),
    ):
        if not changes:
            printed.append(f"{name}: unchanged")
            continue
        frame.to_csv(expected_dir / name, index=False, float_format=fmt)
        printed.append(f"{name}: {len(changes)} change(s)")
        printed += [f"  {line}" for line in changes]
    for line in printed:
        echo(line)
    echo(f"expectation written to {expected_dir}")
    return printed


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
