"""Control characters that escapes produce, and names from every source held to one rule."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import parse_scalar
from npmdm_cli.config.schema import ExperimentConfig, experiment_name
from npmdm_cli.config.yaml import load_yaml

BASE = {
    "duration_s": 0.1,
    "controllers": ["pi_sfc"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 1.0},
}


def problems(tmp_path, text: str) -> list[str]:
    path = tmp_path / "c.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    return info.value.problems


@pytest.mark.parametrize(
    ("escape", "code"),
    [("\\e[31m", "U+001B"), ("\\r", "U+000D"), ("\\0", "U+0000"), ("\\x9b", "U+009B")],
)
def test_escaped_control_character_in_a_value_is_refused(tmp_path, escape, code):
    (line,) = problems(tmp_path, f'duration_s: 1\nreference:\n  kind: "a{escape}b"\n')
    assert (
        line
        == f"{tmp_path / 'c.yaml'}:3: reference.kind: control character {code} in a string (remove it)"
    )


def test_escaped_control_character_in_a_list_item_and_a_key(tmp_path):
    (line,) = problems(tmp_path, 'a: 1\nb: [x, "y\\ez"]\n')
    assert line.endswith(":2: b.1: control character U+001B in a string (remove it)")
    (line,) = problems(tmp_path, 'a: 1\n"k\\e": 1\n')
    assert line.endswith(":2: control character U+001B in a key (remove it)")


def test_tab_and_newline_escapes_stay_allowed(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text('description: "a\\tb\\nc"\nd: |\n  two\n  lines\n', encoding="utf-8")
    data, _ = load_yaml(path)
    assert data == {"description": "a\tb\nc", "d": "two\nlines\n"}


def test_escaped_control_character_in_a_set_value_is_refused():
    with pytest.raises(ConfigError) as info:
        parse_scalar('"\\e[1m"')
    assert info.value.problems == [
        "cannot parse value '\"\\\\e[1m\"': control character U+001B in a string (remove it)"
    ]


@pytest.mark.parametrize("name", ["..", ".", "...", ".hidden", "a/b", "a b", "-x", "a\\b", ""])
def test_bad_names_are_refused_by_the_rule(name):
    assert "is not a name" in limits.name_problem(name)


@pytest.mark.parametrize("name", ["table02_sine_sim", "a.b-c_1", "9"])
def test_good_names_pass_the_rule(name):
    assert limits.name_problem(name) is None


@pytest.mark.parametrize("stem", ["...", "..", ".yaml"])
def test_a_stem_that_is_no_name_is_refused(tmp_path, stem):
    path = tmp_path / f"{stem}.yaml"
    with pytest.raises(ConfigError) as info:
        experiment_name({}, path)
    (line,) = info.value.problems
    assert line.startswith(f"{path}: name: no 'name:' given and the file stem ")
    assert "is not a name" in line


def test_a_good_stem_and_a_given_name_are_used(tmp_path):
    assert experiment_name({}, tmp_path / "sine_sweep.yaml") == "sine_sweep"
    assert experiment_name({"name": "mine"}, tmp_path / "....yaml") == "mine"


@pytest.mark.parametrize("name", ["../x", "..", "a/b"])
def test_schema_refuses_a_written_name_that_is_no_name(name):
    with pytest.raises(ValidationError, match="is not a name"):
        ExperimentConfig.model_validate({**BASE, "name": name})


@pytest.mark.parametrize("name", ["../x", "a b", ".."])
def test_schema_refuses_a_controller_name_that_is_no_name(name):
    ctrl = {"preset": "pi_sfc", "name": name}
    with pytest.raises(ValidationError, match="controllers.0.name: .* is not a name"):
        ExperimentConfig.model_validate({**BASE, "controllers": [ctrl]})
