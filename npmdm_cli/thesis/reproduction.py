"""``reproduction.csv`` and the lines ``npmdm reproduce`` prints.

:func:`gather` puts the experiments' ``comparison.csv`` in one frame;
:func:`write_reproduction` writes it and the printed lines, or reuses both from a stamp.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from npmdm_cli.published import verdicts as V
from npmdm_cli.published.compare import COLUMNS as COMPARISON_COLUMNS
from npmdm_cli.published.evaluation import verdict
from npmdm_cli.report import stamp
from npmdm_cli.report.claims import left_out

if TYPE_CHECKING:
    import pandas as pd


def gather(results_root: Path, names: list[str]) -> pd.DataFrame:
    """The ``comparison.csv`` of each experiment in ``names``, one frame with "experiment"
    (none: an empty frame with the columns, so that its csv reads back)."""
    import pandas as pd  # late: a stamped reproduction needs no pandas

    frames = []
    for name in names:
        path = results_root / name / "comparison.csv"
        if path.exists() and path.stat().st_size:
            f = pd.read_csv(path, dtype={"row": str})
            if len(f):
                f.insert(0, "experiment", name)
                frames.append(f)
    if not frames:
        return pd.DataFrame(columns=["experiment", *COMPARISON_COLUMNS, "row_value"])
    return pd.concat(frames, ignore_index=True)


def summary_rows(reproduced: pd.DataFrame) -> list[str]:
    """Per table and metric: cells, median ratio, fractions within x1.25/x1.5/x2, verdict.

    The verdicts and their bars are :mod:`npmdm_cli.published.verdicts`'; the bars are
    printed once above the rows and beside each verdict.
    """
    if reproduced.empty:
        return []
    return [f"  verdict bars: {V.bars_text()}", *V.summary_lines(reproduced)]


def comparison_rows(reproduced: pd.DataFrame) -> list[str]:
    """Every published-vs-simulated row as a fixed-width line (header first)."""
    if reproduced.empty:
        return []
    lines = [
        f"  {'table':>5}  {'row':<12} {'controller':<17} {'metric':<13} "
        f"{'published':>10} {'simulated':>10} {'ratio':>6}"
    ]
    for r in reproduced.itertuples(index=False):
        lines.append(
            f"  {r.table:>5}  {str(r.row):<12} {str(r.controller):<17} {r.metric:<13} "
            f"{r.published:>10.4g} {r.simulated:>10.4g} {r.ratio:>6.2f}"
        )
    return lines


def claim_rows(claims: pd.DataFrame) -> list[str]:
    """One line per claim: the two-sided verdict, the one-sided 'at least' criterion's (the
    text's bar alone) where it differs, then the claim, its bar (``criterion``), and why it
    was not run or not judged (:func:`npmdm_cli.published.evaluation.verdict`).

    Examples
    --------
    >>> import pandas as pd
    >>> claim_rows(pd.DataFrame([{"claim": "A beats B", "criterion": "A < B", "holds": True,
    ...                           "note": ""}]))
    ['  holds         A beats B [bar: A < B]']
    """
    lines = []
    for r in claims.itertuples(index=False):
        note = r.note if isinstance(r.note, str) else ""
        v = verdict(r.holds, note)
        why = note.removeprefix(f"{v}: ")  # why not run or not judged; or what it shows
        one_sided = verdict(getattr(r, "at_least", r.holds), note)
        at_least = (
            f" [one-sided 'at least': {one_sided}]" if one_sided not in (v, "not run") else ""
        )
        crit = getattr(r, "criterion", "")
        bar = f" [bar: {crit}]" if isinstance(crit, str) and crit else ""
        lines.append(f"  {v:<13} {r.claim}{bar}{f' ({why})' if why else ''}{at_least}")
    return lines


def echo_lines(
    reproduced: pd.DataFrame, claims: pd.DataFrame, left: dict[str, str] | None = None
) -> dict[str, list[str]]:
    """What is printed: the published-vs-simulated rows (``"rows"``) or the per-table
    summary (``"summary"``), each followed by the claims; first a ``not judged:`` line
    for each experiment of ``left`` (experiment -> why), which neither holds."""
    head = [f"not judged: {why}" for why in (left or {}).values()]
    head.append("published vs simulated (ratio = simulated / published):")
    tail = ["claims:", *claim_rows(claims)]
    if reproduced.empty and left:
        head.append("  none: every experiment run is left out (above)")
    return {
        "rows": [*head, *comparison_rows(reproduced), *summary_rows(reproduced), *tail],
        "summary": [*head, *summary_rows(reproduced), *tail],
    }


def _has_manifest(results_root: Path, name: str) -> bool:
    return (results_root / name / "manifest.json").is_file()


STAMP = ".reproduce-stamp.json"
"""The stamp of ``reproduction.csv`` and the printed lines in the results folder."""


def write_reproduction(
    results_root: Path, names: list[str], claims_path: Path, need_frame: bool
) -> tuple[pd.DataFrame | None, dict[str, list[str]]]:
    """Write ``reproduction.csv``; return the reproduction (None if not needed) and the
    lines to print (:func:`echo_lines`).

    Both follow from the experiments' ``comparison.csv``, ``claims.csv`` and this code:
    while the stamp (:data:`STAMP`) matches them and ``reproduction.csv`` is unchanged,
    nothing is read or written (and pandas is not imported) unless ``need_frame``. An
    experiment that did not run as the catalogue gives it (a tuned controller: its manifest,
    :func:`npmdm_cli.report.claims.left_out`) is left out of both, as the report and the
    claims leave it out, and named in a ``not judged:`` line.
    """
    left = left_out(
        results_root, [results_root / n for n in names if _has_manifest(results_root, n)]
    )
    names = [n for n in names if n not in left]
    parts = {
        "names": names,
        "left": left,
        "comparisons": [stamp.file_sha(results_root / n / "comparison.csv") for n in names],
        "claims": stamp.file_sha(claims_path),
        "code": stamp.code_digest(
            "thesis/reproduction.py", "published/evaluation.py", "published/verdicts.py"
        ),
    }
    digest = stamp.digest_of(parts)
    out = results_root / "reproduction.csv"
    lines = stamp.load(results_root / STAMP, digest)
    if lines is not None and not need_frame:
        return None, lines
    import pandas as pd  # late: only when the stamp is stale or the frame is needed

    reproduced = gather(results_root, names)
    reproduced.to_csv(out, index=False, float_format="%.6g")
    lines = echo_lines(reproduced, pd.read_csv(claims_path), left)
    stamp.save(results_root / STAMP, digest, [out], lines)
    return reproduced, lines
