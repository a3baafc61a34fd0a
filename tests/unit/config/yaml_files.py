"""Helpers of the config tests: a YAML text as a file, loaded, or its one-line problems."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.yaml import load_yaml


def write(tmp_path: Path, text: str, name: str = "cfg.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def load_text(tmp_path: Path, text: str) -> tuple[dict, dict]:
    return load_yaml(write(tmp_path, text))


def problems_of(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    return info.value.problems
