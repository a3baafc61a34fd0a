"""Rules of the ruamel-based loader beyond the acceptance tests of test_loader.py."""

from __future__ import annotations

import pytest

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.yaml import load_yaml


def load(tmp_path, text: str):
    path = tmp_path / "c.yaml"
    path.write_text(text, encoding="utf-8")
    return load_yaml(path)


@pytest.mark.parametrize("tag", ["!!set {x, y}", "!!timestamp 2024-01-01", "!!binary aGk=", "!x 1"])
def test_tags_outside_the_rules_are_refused(tmp_path, tag):
    with pytest.raises(ConfigError, match="could not determine a constructor"):
        load(tmp_path, f"a: {tag}\n")


def test_a_reused_anchor_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r":2: YAML syntax error: found duplicate anchor 'a'"):
        load(tmp_path, "a: &a 1\nb: &a 2\nc: *a\n")


def test_merge_order_and_precedence(tmp_path):
    data, lines = load(
        tmp_path, "a: &x {k: 1, j: 2}\nb: &y {k: 5}\nc: {<<: [*x, *y, {z: 1}], j: 9}\n"
    )
    assert data["c"] == {"k": 1, "j": 9, "z": 1}
    assert list(data["c"]) == ["z", "k", "j"]  # as PyYAML orders a merge list
    assert lines[("c", "k")] == 1 and lines[("c", "j")] == 3


def test_yaml12_syntax_of_a_shipped_style_config(tmp_path):
    data, _ = load(tmp_path, "a: 1e-9\nb: off\nc: [yes, no]\nd: 010\ne: 0x1F\n")
    assert data == {"a": 1e-9, "b": "off", "c": ["yes", "no"], "d": 10, "e": "0x1F"}
