"""``load_yaml`` of :mod:`npmdm_cli.config.yaml`: its errors and the line of every key."""

from __future__ import annotations

import pytest
from yaml_files import load_text, problems_of, write  # tests/unit/config/yaml_files.py

from npmdm_cli.config.yaml import load_yaml

# load_yaml: errors


def test_duplicate_top_level_key_names_key_and_both_lines(tmp_path):
    path = write(tmp_path, "controller: mrac\nseed: 1\ncontroller: dfmrac\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:3: controller: ")
    assert "duplicate key 'controller'" in problem
    assert "line 1" in problem and "line 3" in problem


def test_duplicate_nested_keys_are_all_reported_with_paths(tmp_path):
    path = write(
        tmp_path,
        """
        reference:
          amplitude_m: 1e-9
          frequency_hz: 1
          amplitude_m: 2e-9
        controllers:
          - name: a
            gains: {kp: 1, kp: 2}
        """,
    )
    problems = problems_of(path)
    assert len(problems) == 2
    first, second = problems
    assert first.startswith(f"{path}:4: reference.amplitude_m: duplicate key 'amplitude_m'")
    assert "line 2" in first and "line 4" in first
    assert second.startswith(f"{path}:7: controllers.0.gains.kp: duplicate key 'kp'")


def test_duplicate_in_anchored_mapping_is_reported(tmp_path):
    path = write(tmp_path, "base: &b\n  x: 1\n  x: 2\nother:\n  <<: *b\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:3: base.x: duplicate key 'x'")


def test_keys_equal_after_resolution_are_duplicates(tmp_path):
    (problem,) = problems_of(write(tmp_path, "1: a\n01: b\n"))
    assert "duplicate key 1" in problem


def test_syntax_error_reports_line(tmp_path):
    path = write(tmp_path, "a: 1\nb: c: 2\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:2: YAML syntax error: ")
    assert "mapping values are not allowed here" in problem


def test_unclosed_flow_sequence_reports_line(tmp_path):
    path = write(tmp_path, "a: 1\nb: [1, 2\nc: 3\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:3: YAML syntax error: ")
    assert "(line 2)" in problem


def test_tab_indentation_is_a_syntax_error(tmp_path):
    path = write(tmp_path, "a:\n\tb: 1\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:2: YAML syntax error")


def test_multiple_documents_are_an_error(tmp_path):
    path = write(tmp_path, "a: 1\n---\nb: 2\n")
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:2: ")
    assert "single document" in problem


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}: cannot read config: No such file")


def test_directory_is_not_readable(tmp_path):
    (problem,) = problems_of(tmp_path)
    assert problem.startswith(f"{tmp_path}: cannot read config: ")


def test_non_utf8_file(tmp_path):
    path = tmp_path / "latin.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    (problem,) = problems_of(path)
    assert "not UTF-8" in problem


def test_accepts_str_path(tmp_path):
    path = write(tmp_path, "a: 1\n")
    assert load_yaml(str(path)) == ({"a": 1}, {("a",): 1})


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("\n- 1\n- 2\n", 2, "got a list"),
        ("just a string\n", 1, "got the scalar 'just a string'"),
        ("42\n", 1, "42"),
    ],
)
def test_non_mapping_root(tmp_path, text, line, fragment):
    path = write(tmp_path, "x")
    path.write_text(text)
    (problem,) = problems_of(path)
    assert problem.startswith(f"{path}:{line}: <root>: expected a mapping")
    assert fragment in problem


@pytest.mark.parametrize("text", ["", "# only a comment\n", "---\n", "null\n"])
def test_empty_document(tmp_path, text):
    path = tmp_path / "empty.yaml"
    path.write_text(text)
    (problem,) = problems_of(path)
    assert problem == f"{path}: <root>: the config is empty; expected a mapping of keys"


# load_yaml: line numbers


def test_line_numbers_of_nested_keys_and_list_items(tmp_path):
    data, lines = load_text(
        tmp_path,
        """
        # comment line 1
        reference:
          amplitude_m: 1e-9

          frequency_hz: 2.5
        sweep:
          product:
            reference.amplitude_m: [1e-9,
              2e-9]
            seed:
              - 1
              - 2
        controllers:
          - name: pisfc
            gains:
              kp: 1
          - {name: mrac, gamma: 5e-4}
        """,
    )
    assert data["sweep"]["product"]["reference.amplitude_m"] == [1e-9, 2e-9]
    assert lines[("reference",)] == 2
    assert lines[("reference", "amplitude_m")] == 3
    assert lines[("reference", "frequency_hz")] == 5
    assert lines[("sweep", "product")] == 7
    assert lines[("sweep", "product", "reference.amplitude_m")] == 8
    assert lines[("sweep", "product", "reference.amplitude_m", 0)] == 8
    assert lines[("sweep", "product", "reference.amplitude_m", 1)] == 9
    assert lines[("sweep", "product", "seed", 0)] == 11
    assert lines[("sweep", "product", "seed", 1)] == 12
    assert lines[("controllers", 0)] == 14
    assert lines[("controllers", 0, "name")] == 14
    assert lines[("controllers", 0, "gains", "kp")] == 16
    assert lines[("controllers", 1)] == 17
    assert lines[("controllers", 1, "gamma")] == 17
    assert () not in lines


def test_every_key_and_item_has_a_line(tmp_path):
    data, lines = load_text(tmp_path, "a:\n  b: [1, {c: 2}]\n  d: {e: [3]}\n")

    def paths(node, prefix=()):
        items = (
            node.items()
            if isinstance(node, dict)
            else enumerate(node)
            if isinstance(node, list)
            else []
        )
        for key, value in items:
            yield prefix + (key,)
            yield from paths(value, prefix + (key,))

    assert set(paths(data)) == set(lines)


def test_aliases_are_described_once(tmp_path):
    data, lines = load_text(tmp_path, "a: &a {x: 1}\nb: *a\n")
    assert data["b"] == {"x": 1}
    assert lines[("b",)] == 2
    assert lines[("a", "x")] == 1


def test_a_cycle_through_an_alias_is_a_config_error(tmp_path):
    # a self-containing list would recurse forever in validation and hashing
    problems = problems_of(write(tmp_path, "a: 1\nc: &c [1, *c]\n"))
    assert problems == [f"{tmp_path / 'cfg.yaml'}:2: an alias refers to a node that contains it"]
