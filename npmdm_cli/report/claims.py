"""``claims.csv`` of a results folder, evaluated again only when its inputs change.

``claims.csv`` depends only on the ``runs.csv`` of the experiments the claims need, the
weight-drift traces, the published data and the claims' code: :func:`write_claims` keeps
their SHA-256 in a stamp (:data:`STAMP`, :func:`npmdm_cli.report.stamp.load`) and does not
evaluate again while it matches and the files it wrote are unchanged.
"""

from __future__ import annotations

import json
from pathlib import Path

from npmdm_cli.published.claims import CLAIMS
from npmdm_cli.published.evaluation import evaluate
from npmdm_cli.published.judged import not_judged
from npmdm_cli.published.tables import DATA_PATH
from npmdm_cli.report import stamp
from npmdm_cli.study.records import atomic_write_text

STAMP = ".claims-stamp.json"
"""The claims' stamp in a results folder."""


def left_out(
    results_root: Path,
    dirs: list[Path] | None = None,
    catalogue: Path | None = None,
    expected_model: str | None = None,
) -> dict[str, str]:
    """Folder (relative to ``results_root``) -> why its experiment is not judged
    (:func:`npmdm_cli.published.judged.not_judged` of its manifest, against ``catalogue``
    if given, under ``expected_model``, default the nominal one), for the experiments of
    ``dirs`` left out: a tuned controller, ``--set``, another model than the one expected.
    ``dirs`` defaults to the folders of the experiments a claim needs that have a manifest
    (one not run leaves its claim saying what is missing)."""
    root = Path(results_root)
    if dirs is None:
        needs = sorted({e for c in CLAIMS for e in c.needs})
        dirs = [root / e for e in needs if (root / e / "manifest.json").is_file()]
    out = {}
    for d in dirs:
        why = not_judged(json.loads((d / "manifest.json").read_text()), catalogue, expected_model)
        if why is not None:
            out[d.relative_to(root).as_posix()] = why
    return out


def inputs_digest(results_root: Path, left: dict[str, str] | None = None) -> str:
    """SHA-256 of everything :func:`~npmdm_cli.published.evaluation.evaluate` reads under
    ``results_root``.

    The ``runs.csv`` of every experiment a claim needs (or its absence), the name, size and
    modification time of the weight-drift traces, the published data, the source of
    :mod:`npmdm_cli.published`, the library versions, and the folder's name (the notes of
    claims not evaluated quote paths). ``left`` is :func:`left_out` of the folder when the
    caller has it.
    """

    root = Path(results_root)
    needs = sorted({e for c in CLAIMS for e in c.needs})
    parts = {
        "root": str(root),
        "runs": {e: stamp.file_sha(root / e / "runs.csv") for e in needs},
        "traces": stamp.trace_files(root / "weight_drift" / "traces"),
        "left_out": left_out(root) if left is None else left,
        "published": stamp.file_sha(Path(str(DATA_PATH))),
        "code": stamp.code_digest(
            "published/claims.py",
            "published/evaluation.py",
            "published/tables.py",
            "published/judged.py",
        ),
    }
    return stamp.digest_of(parts)


def write_claims(results_root: Path, model: str | None = None) -> Path:
    """Evaluate the claims into ``claims.csv`` and ``claims.json``; returns the csv's path.

    ``model`` is the model the folder's runs are judged under (``models/M/`` of
    ``reproduce --model M``; default the nominal one, :func:`left_out`). Nothing is
    evaluated when the stamp matches :func:`inputs_digest` and both files are unchanged
    since they were written.
    """

    root = Path(results_root)
    path, as_json = root / "claims.csv", root / "claims.json"
    left = left_out(root, expected_model=model)
    digest = inputs_digest(root, left)
    if stamp.load(root / STAMP, digest) is not None:
        return path
    frame = evaluate(root, left)
    atomic_write_text(path, frame.to_csv(index=False), False)
    atomic_write_text(as_json, json.dumps(frame.to_dict("records"), indent=2, default=str), False)
    stamp.save(root / STAMP, digest, [path, as_json], {})
    return path
