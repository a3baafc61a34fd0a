"""The import-linter configuration of ``pyproject.toml`` (``[tool.importlinter]``), read once
for the tests of the import graph and of the package map."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LINT = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]


def layers_contract() -> dict:
    """The one ``layers`` contract."""
    (contract,) = [c for c in LINT["contracts"] if c["type"] == "layers"]
    return contract


def layers() -> list[tuple[set[str], bool]]:
    """The layers contract's layers, top first: ``(packages, independent)``."""
    out = []
    for line in layers_contract()["layers"]:
        sep = "|" if "|" in line else ":"
        out.append(({s.strip().strip("()") for s in line.split(sep)}, sep == "|"))
    return out
