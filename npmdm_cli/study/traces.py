"""A trace's integrity: the size and SHA-256 its record keeps, checked before it is reused."""

from __future__ import annotations

import hashlib
import stat
from pathlib import Path
from typing import Any

__all__ = ["trace_digest", "verify_trace"]


def trace_digest(path: Path) -> tuple[int, str]:
    """``(size in bytes, SHA-256)`` of a trace file, as its record keeps them."""
    h = hashlib.sha256()
    size = 0
    with path.open("rb") as fh:
        while chunk := fh.read(1 << 20):
            h.update(chunk)
            size += len(chunk)
    return size, h.hexdigest()


def verify_trace(path: Path, rec: dict[str, Any]) -> str | None:
    """None if ``path`` is the trace ``rec`` was recorded with, else why not.

    The record keeps the trace's size and SHA-256 (:func:`trace_digest`): a truncated,
    replaced or missing trace is recomputed with its run.
    """
    if "trace_sha256" not in rec:
        return "its record names no trace"
    try:
        st = path.stat()
    except FileNotFoundError:
        return "missing"
    except OSError as exc:
        return f"unreadable ({type(exc).__name__})"
    if not stat.S_ISREG(st.st_mode):
        return "not a regular file"
    if st.st_size != rec.get("trace_bytes"):
        return f"{st.st_size} bytes, its record says {rec.get('trace_bytes')} (truncated?)"
    try:
        if trace_digest(path)[1] != rec["trace_sha256"]:
            return "its contents do not match its record's digest"
    except OSError as exc:
        return f"unreadable ({type(exc).__name__})"
    return None
