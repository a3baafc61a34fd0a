"""The package map of the README and docs/architecture.md against the tree and the layers
contract of ``pyproject.toml``."""

from __future__ import annotations

import re

from import_contracts import LINT, ROOT, layers


def test_the_readme_package_map_is_the_contract_and_the_tree() -> None:
    """The README's layer line is the layers contract (bottom to top) and its package table
    names every subpackage of the tree (and no other)."""
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```text\n(util[^`]*)```", text)
    assert block, "README: the layer line (```text util ... ```) not found"
    readme_layers = [
        {name.strip() for name in layer.split("|")}
        for layer in " ".join(block.group(1).split()).split("<")
    ]
    assert readme_layers == [names for names, _ in reversed(layers())]
    root = ROOT / LINT["root_package"]
    packages = {p.name for p in root.iterdir() if (p / "__init__.py").is_file()}
    table = {
        name
        for row in re.findall(r"^\| (`[^|]*) \|", text, flags=re.MULTILINE)
        for name in re.findall(r"`(\w+)/`", row)
    }
    assert table == packages, f"README table {sorted(table ^ packages)}"


def test_docs_architecture_names_every_module() -> None:
    """docs/architecture.md names every module of the package (as `name` or `name.py`)."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    named = {n.removesuffix(".py").rstrip("/") for n in re.findall(r"`([\w/.]+)`", text)}
    root = ROOT / LINT["root_package"]
    missing = [
        str(path.relative_to(root))
        for path in sorted(root.rglob("*.py"))
        if path.name != "__init__.py" and path.stem not in named
    ]
    assert not missing, f"docs/architecture.md does not name {missing}"
