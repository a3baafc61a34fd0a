"""Small modules named for what they hold."""

from __future__ import annotations

from pathlib import Path


def test_no_module_is_over_450_lines():
    """Small modules named for what they hold: none over 450 lines."""
    root = Path(__file__).resolve().parents[2] / "npmdm_cli"
    long = {
        str(p.relative_to(root)): n
        for p in root.rglob("*.py")
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > 450
    }
    assert not long, long
