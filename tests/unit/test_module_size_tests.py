"""The tests' and the benchmarks' modules are small too: none over 450 lines.

The package's own modules are checked by ``test_module_size.py``; this file checks
``tests/`` and ``benchmarks/``.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MAX_LINES = 450


def _line_counts() -> dict[str, int]:
    """``{path relative to the checkout: lines}`` of every ``*.py`` in tests/ and benchmarks/."""
    return {
        path.relative_to(ROOT).as_posix(): len(path.read_text(encoding="utf-8").splitlines())
        for folder in ("tests", "benchmarks")
        for path in sorted((ROOT / folder).rglob("*.py"))
    }


def test_no_test_or_benchmark_module_is_over_450_lines():
    long = {path: n for path, n in _line_counts().items() if n > MAX_LINES}
    assert not long, f"over {MAX_LINES} lines: {long}"
