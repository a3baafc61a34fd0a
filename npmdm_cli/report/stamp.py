"""A content-hash stamp per experiment folder: skip re-rendering what has not changed.

``npmdm reproduce`` reuses every finished run, then reports each experiment again. The
tables, ``comparison.csv``, the thesis-layout tables, the figures and the body of the
experiment's page depend only on

* the bytes of ``runs.csv``;
* ``manifest.json`` without the fields that change at every call (:data:`VOLATILE`:
  times, counts of reused runs, git revision), which only the provenance line shows;
* the bytes of the published data (``published/data/published.csv``);
* the rendering code (:func:`npmdm_cli.fingerprint.source_hash` of ``report/``,
  ``analysis/`` and the comparison with the published tables) and the versions of numpy, pandas and
  matplotlib;
* the name, size and modification time of each trace file (as the trace figures' own
  cache keys them, :func:`npmdm_cli.report.traces.trace_tasks`).

:func:`write_stamp` records the SHA-256 of these inputs in ``<experiment>/.report-stamp.json``
together with the SHA-256 of every artefact and the page blocks, whose provenance line is
kept as a placeholder. :func:`fresh_page` returns those blocks, provenance filled in from
the current manifest, when the inputs hash to the stamp's digest and every artefact is on
disk with its recorded content; otherwise None and the caller renders everything. Both
paths write the pages from the same blocks, so a cached render is byte-identical to an
uncached one. Standard library only, so a reused experiment needs neither pandas nor
matplotlib.

The same pattern keys the pages and files of a whole results folder
(:func:`load` / :func:`save`): the claims (``claims.csv``, :mod:`npmdm_cli.report.claims`),
the reproduction table and the lines ``npmdm reproduce`` prints
(:mod:`npmdm_cli.thesis.reproduction`) and the index page (:mod:`npmdm_cli.report.pages`),
whose provenance lines are placeholders filled in at each call (:func:`freeze`,
:func:`thaw`).
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

from npmdm_cli.fingerprint import PACKAGE_ROOT, library_version, source_hash
from npmdm_cli.study.records import atomic_write_text

__all__ = [
    "STAMP",
    "VOLATILE",
    "clear",
    "code_digest",
    "digest_of",
    "file_sha",
    "freeze",
    "fresh_page",
    "input_digest",
    "load",
    "roundtrip",
    "save",
    "scenarios",
    "thaw",
    "trace_files",
    "write_stamp",
]

STAMP = ".report-stamp.json"
"""The stamp's file name inside an experiment folder."""
VOLATILE: frozenset[str] = frozenset(
    {
        "started",
        "finished",
        "wall_s",
        "n_computed",
        "n_reused",
        "jobs",
        "scheduler",
        "git_revision",
        "git_dirty",
        "code_source",
        "npmdm",
    }
)
"""Manifest fields that change at each call and appear only in the provenance line."""
CODE_PARTS = (
    "report",
    "analysis",
    "published/compare.py",
    "published/tables.py",
    "published/verdicts.py",
    "fingerprint.py",
)
"""The package files whose source the rendered artefacts depend on (with the libraries)."""
_LIBRARIES = ("numpy", "pandas", "matplotlib")
_PROVENANCE = "\x00provenance\x00"


@functools.cache
def code_digest(*parts: str) -> str:
    """Source hash of the package files ``parts`` and the versions of numpy, pandas and
    matplotlib (once per process and ``parts``)."""
    versions = [f"{lib}={library_version(lib)}" for lib in _LIBRARIES]
    return source_hash(*parts) + ";" + ";".join(versions)


def _code_digest() -> str:
    """:func:`code_digest` of the rendering code (:data:`CODE_PARTS`)."""
    return code_digest(*CODE_PARTS)


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def file_sha(path: Path) -> str | None:
    """SHA-256 of a file's bytes, None if it is not a file."""
    path = Path(path)
    return _sha(path) if path.is_file() else None


def trace_files(traces: Path) -> list[list]:
    """``[name, size, mtime_ns]`` of each ``*.npz`` in ``traces`` (empty if no folder)."""
    traces = Path(traces)
    if not traces.is_dir():
        return []
    return [[p.name, p.stat().st_size, p.stat().st_mtime_ns] for p in sorted(traces.glob("*.npz"))]


def digest_of(parts: object) -> str:
    """SHA-256 of ``parts`` as sorted-key JSON (non-JSON values as ``str``)."""
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()


def input_digest(results_dir: Path, manifest: dict) -> str:
    """SHA-256 of everything an experiment's artefacts and page body depend on."""
    results_dir = Path(results_dir)
    stable = {k: v for k, v in manifest.items() if k not in VOLATILE}
    parts = {
        "runs": _sha(results_dir / "runs.csv"),
        "manifest": stable,
        "published": _sha(PACKAGE_ROOT / "published" / "data" / "published.csv"),
        "code": _code_digest(),
        "traces": trace_files(results_dir / "traces"),
    }
    return digest_of(parts)


def _freeze(blocks: list[tuple], base: Path, provenance: str | None) -> list[list]:
    """Blocks as JSON-able lists: image paths relative to ``base``, provenance a placeholder
    (``provenance`` None: texts as they are)."""

    def conv(x):
        if isinstance(x, Path):
            return {"path": x.resolve().relative_to(base.resolve()).as_posix()}
        if isinstance(x, str):
            return x if provenance is None else x.replace(provenance, _PROVENANCE)
        if isinstance(x, list | tuple):
            return [conv(y) for y in x]
        if isinstance(x, dict):
            return {k: conv(v) for k, v in x.items()}
        return x

    return [conv(b) for b in blocks]


def _thaw(frozen: list[list], base: Path, provenance: str) -> list[tuple]:
    """The inverse of :func:`_freeze` with the current ``provenance``."""
    return thaw(frozen, base, {_PROVENANCE: provenance})


def roundtrip(blocks: list[tuple], base: Path, provenance: str) -> tuple[list[list], list[tuple]]:
    """The frozen blocks and the blocks thawed back (what both render paths write)."""
    frozen = _freeze(blocks, Path(base), provenance)
    return frozen, _thaw(frozen, Path(base), provenance)


def write_stamp(
    results_dir: Path,
    digest: str,
    written: list[Path],
    page: tuple[str, list[list]],
    scenarios: list[tuple[str, str]],
) -> None:
    """Record ``digest``, the artefacts ``written`` (with their SHA-256), the frozen page
    ``(title, blocks)`` and the trace scenarios ``(slug, label)`` the index page shows."""
    results_dir = Path(results_dir)
    outputs = {p.resolve().relative_to(results_dir.resolve()).as_posix(): _sha(p) for p in written}
    data = {"digest": digest, "outputs": outputs, "title": page[0], "blocks": page[1]}
    data["scenarios"] = [list(s) for s in scenarios]
    atomic_write_text(results_dir / STAMP, json.dumps(data), False)


def fresh_page(
    results_dir: Path, digest: str, provenance: str
) -> tuple[list[Path], tuple[str, list[tuple]]] | None:
    """The artefacts and the page ``(title, blocks)`` of a stamp matching ``digest``, else None.

    None also when an artefact recorded in the stamp is missing or its content changed,
    or the stamp is unreadable.
    """
    results_dir = Path(results_dir)
    try:
        data = json.loads((results_dir / STAMP).read_text(encoding="utf-8"))
        if data["digest"] != digest:
            return None
        written = [results_dir / rel for rel in data["outputs"]]
        for path, sha in zip(written, data["outputs"].values(), strict=True):
            if not path.is_file() or _sha(path) != sha:
                return None
        return written, (data["title"], _thaw(data["blocks"], results_dir, provenance))
    except (OSError, ValueError, KeyError, TypeError):
        return None


def scenarios(results_dir: Path, manifest: dict) -> list[tuple[str, str]] | None:
    """The trace scenarios ``(slug, label)`` kept in a stamp matching the inputs, else None."""
    try:
        data = json.loads((Path(results_dir) / STAMP).read_text(encoding="utf-8"))
        if data["digest"] != input_digest(results_dir, manifest):
            return None
        return [(str(slug), str(label)) for slug, label in data["scenarios"]]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def clear(results_dir: Path) -> None:
    """Remove the stamp (the next report renders everything)."""
    (Path(results_dir) / STAMP).unlink(missing_ok=True)


def freeze(blocks: list[tuple], base: Path) -> list[list]:
    """Page blocks as JSON-able lists, image paths relative to ``base`` (see :func:`thaw`)."""
    return _freeze(blocks, Path(base), None)


def thaw(frozen: list[list], base: Path, fills: dict[str, str]) -> list[tuple]:
    """The blocks of :func:`freeze`, each placeholder of ``fills`` replaced by its text.

    The placeholders must not occur in one another or in the texts filled in.
    """

    def conv(x, top=False):
        if isinstance(x, dict) and set(x) == {"path"}:
            return Path(base) / x["path"]
        if isinstance(x, str):
            for key, text in fills.items():
                x = x.replace(key, text)
            return x
        if isinstance(x, list):
            items = [conv(y) for y in x]
            return tuple(items) if top else items
        if isinstance(x, dict):
            return {k: conv(v) for k, v in x.items()}
        return x

    return [conv(b, top=True) for b in frozen]


def load(stamp_path: Path, digest: str | None) -> object | None:
    """The payload saved in ``stamp_path`` if its digest is ``digest`` and every output it
    records is on disk with the recorded SHA-256; else (or if ``digest`` is None) None."""
    if digest is None:
        return None
    stamp_path = Path(stamp_path)
    try:
        data = json.loads(stamp_path.read_text(encoding="utf-8"))
        if data["digest"] != digest:
            return None
        for rel, sha in data["outputs"].items():
            path = stamp_path.parent / rel
            if not path.is_file() or _sha(path) != sha:
                return None
        return data["payload"]
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def save(stamp_path: Path, digest: str | None, outputs: list[Path], payload: object) -> None:
    """Record ``digest``, the SHA-256 of ``outputs`` (files beside or below the stamp) and
    ``payload`` (JSON) in ``stamp_path``; with ``digest`` None remove the stamp instead."""
    stamp_path = Path(stamp_path)
    if digest is None:
        stamp_path.unlink(missing_ok=True)
        return
    base = stamp_path.parent.resolve()
    files = {Path(p).resolve().relative_to(base).as_posix(): _sha(Path(p)) for p in outputs}
    data = {"digest": digest, "outputs": files, "payload": payload}
    atomic_write_text(stamp_path, json.dumps(data), False)
