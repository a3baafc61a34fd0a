"""``--set`` in :mod:`npmdm_cli.config.overrides`: parse_scalar, apply_override, parse_set_option."""

from __future__ import annotations

import pytest
from yaml_files import load_text  # tests/unit/config/yaml_files.py

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import apply_override, parse_scalar, parse_set_option


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1e-9", 1e-9),
        ("[1, 2]", [1, 2]),
        ("[1e-9, 2E-9]", [1e-9, 2e-9]),
        ("{kp: 1, ki: 5e-4}", {"kp": 1, "ki": 5e-4}),
        ("dfmrac", "dfmrac"),
        ("off", "off"),
        ("true", True),
        ("'off'", "off"),
        ('"1e-9"', "1e-9"),
        ("  spaced  ", "spaced"),
        ("a b c", "a b c"),
        ("results/run 1", "results/run 1"),
        ("", None),
        ("null", None),
    ],
)
def test_parse_scalar(text, expected):
    assert parse_scalar(text) == expected
    assert type(parse_scalar(text)) is type(expected)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[1, 2", "YAML syntax error"),
        ("a: b", "block collection"),
        ("- a", "block collection"),
        ("#3", "comment"),
        ("'unterminated", "YAML syntax error"),
        ("!!bool yes", "not a boolean"),
    ],
)
def test_parse_scalar_errors(text, fragment):
    with pytest.raises(ConfigError) as info:
        parse_scalar(text)
    (problem,) = info.value.problems
    assert problem.startswith("cannot parse value ")
    assert fragment in problem


def test_apply_override_sets_nested_values():
    data = {"reference": {"amplitude_m": 1e-9, "frequency_hz": 1}}
    apply_override(data, "reference.amplitude_m", "1e-6")
    assert data == {"reference": {"amplitude_m": 1e-6, "frequency_hz": 1}}


def test_apply_override_creates_intermediate_dicts():
    data: dict = {"sim": None}
    apply_override(data, "sweep.product.seed", "[1, 2, 3]")
    apply_override(data, "sim.dt", "5e-4")
    apply_override(data, "top", "off")
    assert data == {"sweep": {"product": {"seed": [1, 2, 3]}}, "sim": {"dt": 5e-4}, "top": "off"}


def test_apply_override_indexes_lists():
    data = {"controllers": [{"name": "mrac", "gains": [1]}, {"name": "dfmrac"}]}
    apply_override(data, "controllers.0.gains", "[2, 3]")
    apply_override(data, "controllers.1.gamma", "1E-3")
    apply_override(data, "controllers.-1.name", "pisfc")
    apply_override(data, "controllers.0.gains.1", "4")
    assert data == {
        "controllers": [{"name": "mrac", "gains": [2, 4]}, {"name": "pisfc", "gamma": 1e-3}]
    }


def test_apply_override_integer_key_in_mapping():
    data = {"by_seed": {5: "a"}, "names": {}}
    apply_override(data, "by_seed.5", "b")
    apply_override(data, "names.0", "x")  # a mapping: '0' is a string key
    assert data == {"by_seed": {5: "b"}, "names": {"0": "x"}}


@pytest.mark.parametrize(
    ("key", "fragment"),
    [
        ("", "empty key"),
        ("a..b", "empty path component"),
        (".a", "empty path component"),
        ("a.", "empty path component"),
        (
            "reference.amplitude_m.x",
            "cannot set 'x' inside reference.amplitude_m, which is a float",
        ),
        ("name.first", "cannot set 'first' inside name, which is a str"),
        ("controllers.x", "controllers is a list; 'x' is not an index"),
        ("controllers.5", "index 5 is out of range for controllers (length 1)"),
        ("controllers.0.gains.kp", "controllers.0.gains is a list; 'kp' is not an index"),
        ("controllers.0.gains.0.x", "cannot set 'x' inside controllers.0.gains.0, which is an int"),
    ],
)
def test_apply_override_errors(key, fragment):
    data = {"reference": {"amplitude_m": 1e-9}, "name": "run", "controllers": [{"gains": [1]}]}
    with pytest.raises(ConfigError) as info:
        apply_override(data, key, "1")
    (problem,) = info.value.problems
    assert problem.startswith(f"--set {key}: ")
    assert fragment in problem


def test_apply_override_bad_value():
    with pytest.raises(ConfigError) as info:
        apply_override({}, "gains", "[1, 2")
    assert info.value.problems[0].startswith("--set gains: cannot parse value '[1, 2'")


@pytest.mark.parametrize(
    ("item", "expected"),
    [
        ("reference.amplitude_m=1e-6", ("reference.amplitude_m", "1e-6")),
        ("label=a=b", ("label", "a=b")),
        ("empty=", ("empty", "")),
        (" key =value", ("key", "value")),
    ],
)
def test_parse_set_option(item, expected):
    assert parse_set_option(item) == expected


@pytest.mark.parametrize("item", ["novalue", "", "=1", " =1"])
def test_parse_set_option_errors(item):
    with pytest.raises(ConfigError) as info:
        parse_set_option(item)
    assert info.value.problems == [f"--set {item}: expected KEY=VALUE"]


def test_set_round_trip_with_loader(tmp_path):
    data, _ = load_text(tmp_path, "reference:\n  amplitude_m: 1e-9\n")
    apply_override(data, *parse_set_option("reference.amplitude_m=2.5E-9"))
    assert data == {"reference": {"amplitude_m": 2.5e-9}}
