"""The claims of :mod:`npmdm_cli.published.claims` evaluated on a results folder, and verdicts.

A claim is computed only when every experiment it needs (:attr:`Claim.needs`) has a
``runs.csv`` under the results folder; otherwise its verdict is "not run".
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.published.claims import CLAIMS, Claim

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

COLUMNS = ["claim", "source", "published", "simulated", "criterion", "holds", "at_least", "note"]
"""The columns of ``claims.csv``: ``holds`` is the two-sided verdict, ``at_least`` the
one-sided 'at least' criterion's, the text's bar alone (:mod:`npmdm_cli.published.claims`)."""

NOT_RUN = "not run"
"""The note of a claim whose experiments are not under the results root."""

NOT_JUDGED = "not judged"
"""The verdict (and the note's start) of a claim needing an experiment that did not run as
the catalogue gives it (:func:`npmdm_cli.published.judged.not_judged`)."""


def missing_experiments(claim: Claim, results_root: Path) -> list[str]:
    """The experiments ``claim`` needs that have no ``runs.csv`` under ``results_root``."""
    return [e for e in claim.needs if not (Path(results_root) / e / "runs.csv").is_file()]


def verdict(holds: object, note: object = "") -> str:
    """``True`` -> "holds", ``False`` -> "does not hold", anything else -> "not run", or
    "not judged" when the claim's ``note`` says so (:func:`evaluate`).

    Examples
    --------
    >>> verdict(True), verdict(None), verdict(None, "not judged: t ran with --set a=1")
    ('holds', 'not run', 'not judged')
    """
    if isinstance(note, str) and note.startswith(f"{NOT_JUDGED}:"):
        return NOT_JUDGED
    if holds is None or (isinstance(holds, float) and np.isnan(holds)):
        return NOT_RUN
    text = str(holds).strip().lower()
    if text in ("true", "1"):
        return "holds"
    if text in ("false", "0"):
        return "does not hold"
    return NOT_RUN


def evaluate(results_root: Path, left_out: dict[str, str] | None = None) -> pd.DataFrame:
    """Evaluate the claims whose experiments are under ``results_root``.

    A claim lacking one of its experiments (:attr:`Claim.needs`) is not computed: its
    ``holds`` is empty and its note says "not run: needs ...". A claim needing an
    experiment of ``left_out`` (experiment -> why, :func:`npmdm_cli.published.judged.not_judged`)
    is not computed either, its note "not judged: <why>". A claim whose data is present but
    incomplete (failed runs, missing traces) is reported in its note; a computed claim's
    note is what its simulation shows beside the verdict (the 'un' laws' gap).
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    rows = []
    left_out = left_out or {}
    empty = {"published": "", "simulated": "", "criterion": "", "holds": None, "at_least": None}
    for c in CLAIMS:
        missing = missing_experiments(c, results_root)
        unjudged = [left_out[e] for e in c.needs if e in left_out]
        if missing:
            out, note = empty, f"{NOT_RUN}: needs {', '.join(missing)}"
        elif unjudged:
            out, note = empty, f"{NOT_JUDGED}: " + "; ".join(unjudged)
        else:
            try:
                out = dict(c.compute(Path(results_root)))
                note = out.pop("note", "")  # what the simulation shows beside the verdict
                out.setdefault("at_least", out["holds"])  # the same criterion both ways
            except (FileNotFoundError, KeyError, ValueError) as exc:
                out, note = empty, f"not evaluated: {type(exc).__name__}: {exc}"
        rows.append({"claim": c.text, "source": c.source, **out, "note": note})
    return pd.DataFrame(rows, columns=COLUMNS)


def claims_held(claims: pd.DataFrame, column: str = "holds") -> tuple[int, int]:
    """(claims that hold, claims evaluated) of a ``holds`` column (NaN: not run)."""
    h = claims[column]
    run = h.notna()
    return int(h[run].astype(str).str.lower().isin(["true", "1", "1.0"]).sum()), int(run.sum())


def evaluated_tables(claims: pd.DataFrame, column: str = "holds") -> list[int]:
    """The published tables of the claims a ``holds`` column evaluated (:attr:`Claim.tables`)."""
    tables = {c.text: c.tables for c in CLAIMS}
    done = claims.loc[claims[column].notna(), "claim"]
    return sorted({t for text in done for t in tables.get(text, ())})
