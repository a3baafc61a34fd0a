"""Tests for :mod:`npmdm_cli.config.loader`: strict YAML, ``--set`` overrides, error lines."""

from __future__ import annotations

import math
import pickle
import textwrap
from pathlib import Path
from typing import Annotated, Literal

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from npmdm_cli.config.errors import (
    ConfigError,
    format_path,
    format_validation_error,
    valid_keys_from_model,
)
from npmdm_cli.config.overrides import apply_override, parse_scalar, parse_set_option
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


# --------------------------------------------------------------------------------------
# Scalar resolution
# --------------------------------------------------------------------------------------

FLOAT_SPELLINGS = [
    "1e-9",
    "1E-9",
    "5e-4",
    "-2.5E+3",
    "1e3",
    "1E3",
    "+1e+3",
    ".5",
    "-.5",
    "1.",
    "1.5",
    "1.5e3",
    "6.02214076e23",
    "1_000.5",
    "0.0",
    "-0.0",
]


@pytest.mark.parametrize("text", FLOAT_SPELLINGS)
def test_float_spellings_parse_as_float(text):
    value = parse_scalar(text)
    assert type(value) is float
    assert value == float(text.replace("_", ""))


@pytest.mark.parametrize("text", FLOAT_SPELLINGS)
def test_float_spellings_in_a_file(tmp_path, text):
    data, _ = load_text(tmp_path, f"value: {text}\nlist: [{text}, {text}]\n")
    assert type(data["value"]) is float
    assert data["value"] == float(text.replace("_", ""))
    assert data["list"] == [data["value"]] * 2


@pytest.mark.parametrize(
    ("text", "expected"),
    [("42", 42), ("-7", -7), ("+3", 3), ("0", 0), ("1_000", 1000), ("010", 10), ("007", 7)],
)
def test_integers_stay_int_and_leading_zeros_are_decimal(text, expected):
    value = parse_scalar(text)
    assert type(value) is int
    assert value == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [(".inf", math.inf), ("-.inf", -math.inf), ("+.Inf", math.inf), (".INF", math.inf)],
)
def test_yaml_infinities(text, expected):
    assert parse_scalar(text) == expected


def test_yaml_nan():
    assert math.isnan(parse_scalar(".nan"))


@pytest.mark.parametrize(
    "text",
    [
        "1:20",  # sexagesimal in YAML 1.1
        "190:20:30",
        "2024-01-01",  # timestamp in YAML 1.1
        "2001-12-14t21:59:43.10-05:00",
        "12:30:00",
        "0x1F",
        "0o17",
        "0b101",
        "inf",
        "nan",
        "Infinity",
        "1e",
        "e3",
        "1.2.3",
        "1__0",
        "_1",
        "1_",
        "=",
        "1e-9m",
        "dfmrac",
        "NO",
    ],
)
def test_other_spellings_stay_strings(text):
    assert parse_scalar(text) == text


@pytest.mark.parametrize("text", ["true", "True", "TRUE", "tRuE"])
def test_true(text):
    assert parse_scalar(text) is True


@pytest.mark.parametrize("text", ["false", "False", "FALSE", "fAlSe"])
def test_false(text):
    assert parse_scalar(text) is False


@pytest.mark.parametrize(
    "text",
    [
        "yes",
        "Yes",
        "YES",
        "no",
        "No",
        "NO",
        "on",
        "On",
        "ON",
        "off",
        "Off",
        "OFF",
        "y",
        "Y",
        "n",
        "N",
    ],
)
def test_yaml11_booleans_are_strings(text):
    assert parse_scalar(text) == text


def test_yaml11_booleans_are_strings_as_keys_and_values(tmp_path):
    data, _ = load_text(
        tmp_path,
        """
        on: push
        NO: 1
        controllers: [yes, no, off, y]
        enabled: off
        flag: True
        """,
    )
    assert data == {
        "on": "push",
        "NO": 1,
        "controllers": ["yes", "no", "off", "y"],
        "enabled": "off",
        "flag": True,
    }


@pytest.mark.parametrize("text", ["null", "Null", "NULL", "~", ""])
def test_null(text):
    assert parse_scalar(text) is None


def test_empty_value_in_file_is_none(tmp_path):
    data, _ = load_text(tmp_path, "a:\nb: ~\nc: null\nd: 'null'\n")
    assert data == {"a": None, "b": None, "c": None, "d": "null"}


def test_quoted_scalars_are_strings(tmp_path):
    data, _ = load_text(tmp_path, "a: '1e-9'\nb: \"true\"\nc: '010'\n")
    assert data == {"a": "1e-9", "b": "true", "c": "010"}


def test_explicit_tags_follow_the_same_rules(tmp_path):
    data, _ = load_text(tmp_path, "a: !!float 3\nb: !!str 1e-9\nc: !!int 010\nd: !!bool TRUE\n")
    assert data == {"a": 3.0, "b": "1e-9", "c": 10, "d": True}
    assert type(data["a"]) is float
    (problem,) = problems_of(write(tmp_path, "a: 1\nflag: !!bool yes\n", "bad.yaml"))
    assert problem.startswith(f"{tmp_path / 'bad.yaml'}:2: ")
    assert "'yes' is not a boolean" in problem


def test_unsafe_tags_are_rejected(tmp_path):
    (problem,) = problems_of(write(tmp_path, "a: !!python/object/apply:os.system ['true']\n"))
    assert ":1: " in problem
    assert "could not determine a constructor" in problem


def test_merge_keys_are_supported_and_explicit_keys_override(tmp_path):
    data, lines = load_text(
        tmp_path,
        """
        base: &base
          kp: 1.0
          ki: 2.0
        tuned:
          <<: *base
          ki: 5e-1
        """,
    )
    assert data["tuned"] == {"kp": 1.0, "ki": 0.5}
    assert lines[("tuned", "ki")] == 6
    assert lines[("tuned", "kp")] == 2  # where the merged value is written


# Property tests ------------------------------------------------------------------------

finite_floats = st.floats(allow_nan=False, allow_infinity=False)


@given(finite_floats)
def test_repr_of_any_float_round_trips(x):
    value = parse_scalar(repr(x))
    assert type(value) is float
    assert value == x


@given(finite_floats, st.integers(min_value=0, max_value=17), st.sampled_from(["e", "E"]))
def test_exponent_form_round_trips_as_float(x, digits, letter):
    text = f"{x:.{digits}{letter}}"  # e.g. '1.5e-09', '2E+03'
    value = parse_scalar(text)
    assert type(value) is float
    assert value == float(text)


@given(finite_floats.filter(lambda x: "e" in repr(x)))
def test_repr_exponent_floats_round_trip_in_files(tmp_path_factory, x):
    path = tmp_path_factory.mktemp("prop") / "c.yaml"
    path.write_text(f"x: {x!r}\nxs: [{x!r}]\nnested:\n  - {{v: {x!r}}}\n")
    data, _ = load_yaml(path)
    assert data == {"x": x, "xs": [x], "nested": [{"v": x}]}
    assert type(data["x"]) is float


@given(st.integers())
def test_integers_round_trip(n):
    value = parse_scalar(str(n))
    assert type(value) is int
    assert value == n


def case_variants(words):
    return st.sampled_from(words).flatmap(
        lambda w: st.lists(st.booleans(), min_size=len(w), max_size=len(w)).map(
            lambda flags: "".join(
                c.upper() if f else c.lower() for c, f in zip(w, flags, strict=True)
            )
        )
    )


@given(case_variants(["yes", "no", "on", "off", "y", "n"]))
def test_yes_no_on_off_case_variants_stay_strings(word):
    assert parse_scalar(word) == word
    assert parse_scalar(f"[{word}]") == [word]
    assert parse_scalar(f"{{{word}: {word}}}") == {word: word}


@given(case_variants(["true", "false"]))
def test_true_false_case_variants_are_booleans(word):
    assert parse_scalar(word) is (word.lower() == "true")


# --------------------------------------------------------------------------------------
# load_yaml: errors
# --------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------
# load_yaml: line numbers
# --------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------
# parse_scalar / apply_override / parse_set_option
# --------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------
# ConfigError and format_path
# --------------------------------------------------------------------------------------


def test_config_error_str_and_problems():
    err = ConfigError(["a.yaml:1: x: bad", "a.yaml: y: required key missing"])
    assert str(err) == "a.yaml:1: x: bad\na.yaml: y: required key missing"
    assert err.problems == ["a.yaml:1: x: bad", "a.yaml: y: required key missing"]
    assert isinstance(err, Exception)


def test_config_error_from_single_string_and_newlines():
    assert ConfigError("--set x: bad").problems == ["--set x: bad"]
    assert ConfigError(["one\ntwo"]).problems == ["one two"]


def test_config_error_pickles():
    err = pickle.loads(pickle.dumps(ConfigError(["p1", "p2"])))
    assert err.problems == ["p1", "p2"]


def test_format_path():
    assert format_path(()) == "<root>"
    assert format_path(("controllers", 0, "gains")) == "controllers.0.gains"


# --------------------------------------------------------------------------------------
# format_validation_error
# --------------------------------------------------------------------------------------


class Reference(BaseModel):
    model_config = ConfigDict(extra="forbid")
    amplitude_m: float = Field(gt=0)
    frequency_hz: float = 1.0


class Controller(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    gains: list[float] = []


class Experiment(BaseModel):
    model_config = ConfigDict(extra="forbid")
    seed: int
    reference: Reference
    controllers: list[Controller] = []


def validation_lines(path: Path, model=Experiment, **kwargs) -> list[str]:
    data, lines = load_yaml(path)
    with pytest.raises(ValidationError) as info:
        model.model_validate(data)
    return format_validation_error(info.value, str(path), lines, data=data, **kwargs)


def test_unknown_key_with_suggestion_from_missing_sibling(tmp_path):
    path = write(tmp_path, "seed: 1\nreference:\n  amplitud_m: 1e-9\n")
    out = validation_lines(path)
    # one mistake, one line: the missing key is the one the unknown key was meant to be
    assert out == [f"{path}:3: reference.amplitud_m: unknown key (did you mean 'amplitude_m'?)"]


def test_unknown_key_with_suggestion_from_valid_keys(tmp_path):
    path = write(tmp_path, "seed: 1\nreference:\n  amplitude_m: 1e-9\n  frequncy_hz: 2\n")
    plain = validation_lines(path)
    assert plain == [f"{path}:4: reference.frequncy_hz: unknown key"]
    valid = {("reference",): ["amplitude_m", "frequency_hz"]}
    suggested = validation_lines(path, valid_keys=valid)
    assert suggested == [
        f"{path}:4: reference.frequncy_hz: unknown key (did you mean 'frequency_hz'?)"
    ]


def test_unknown_key_without_close_match_lists_valid_keys(tmp_path):
    path = write(tmp_path, "seed: 1\nreference: {amplitude_m: 1}\nzzz: 1\n")
    (line,) = validation_lines(path, valid_keys=valid_keys_from_model(Experiment))
    assert line == f"{path}:3: zzz: unknown key (valid keys: controllers, reference, seed)"


def test_wrong_type_shows_input(tmp_path):
    path = write(tmp_path, "seed: many\nreference:\n  amplitude_m: 1e-9\n")
    (line,) = validation_lines(path)
    assert line.startswith(f"{path}:1: seed: Input should be a valid integer")
    assert line.endswith("(got 'many')")


def test_out_of_range_shows_input(tmp_path):
    path = write(tmp_path, "seed: 1\nreference:\n  frequency_hz: 2\n  amplitude_m: -1e-9\n")
    (line,) = validation_lines(path)
    assert line == f"{path}:4: reference.amplitude_m: Input should be greater than 0 (got -1e-09)"


def test_missing_top_level_key_has_no_line(tmp_path):
    path = write(tmp_path, "reference:\n  amplitude_m: 1\n")
    assert validation_lines(path) == [f"{path}: seed: required key missing"]


def test_yaml11_trap_values_reach_the_schema_as_strings(tmp_path):
    path = write(tmp_path, "seed: 1\nreference:\n  amplitude_m: off\n")
    (line,) = validation_lines(path)
    assert line.startswith(f"{path}:3: reference.amplitude_m: Input should be a valid number")
    assert "(got 'off')" in line


def test_list_items_are_located(tmp_path):
    path = write(
        tmp_path,
        """
        seed: 1
        reference: {amplitude_m: 1}
        controllers:
          - name: mrac
          - name: dfmrac
            gains: [1, fast]
          - gains: []
        """,
    )
    out = validation_lines(path)
    assert out == [
        f"{path}:6: controllers.1.gains.1: Input should be a valid number, unable to parse string as a number (got 'fast')",
        f"{path}:7: controllers.2.name: required key missing",
    ]


def test_every_line_names_source_line_and_key(tmp_path):
    path = write(tmp_path, "seed: x\nreference:\n  amplitud_m: 1\ncontrolers: []\n")
    out = validation_lines(path, valid_keys=valid_keys_from_model(Experiment))
    assert len(out) == 3  # 'controllers: required key missing' is the misspelt key's
    for line in out:
        assert line.startswith(f"{path}:")
        assert "https://" not in line
        assert "Experiment" not in line and "Reference" not in line
    assert f"{path}:4: controlers: unknown key (did you mean 'controllers'?)" in out


def test_input_repr_is_truncated(tmp_path):
    path = write(tmp_path, f"seed: {'x' * 200}\nreference: {{amplitude_m: 1}}\n")
    (line,) = validation_lines(path)
    got = line[line.index("(got ") + 5 : -1]
    assert len(got) == 60
    assert got.endswith("...")


def test_model_type_error_drops_model_name(tmp_path):
    path = write(tmp_path, "seed: 1\nreference: 5\n")
    (line,) = validation_lines(path)
    assert line == f"{path}:2: reference: expected a mapping of keys (got 5)"


class Mrac(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal["mrac"]
    gamma: float


class Dfmrac(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal["dfmrac"]
    gains: list[float]


class Tagged(BaseModel):
    model_config = ConfigDict(extra="forbid")
    controllers: list[Annotated[Mrac | Dfmrac, Field(discriminator="kind")]]
    amplitude: float | list[float] = 1.0


def test_union_tags_are_dropped_from_locations(tmp_path):
    path = write(
        tmp_path,
        """
        controllers:
          - kind: dfmrac
            gains: fast
          - kind: dfmrc
          - kind: mrac
          - gamma: 1
        amplitude: big
        """,
    )
    data, lines = load_yaml(path)
    with pytest.raises(ValidationError) as info:
        Tagged.model_validate(data)
    expected = [
        f"{path}:3: controllers.0.gains: Input should be a valid list (got 'fast')",
        f"{path}:4: controllers.1.kind: unknown value 'dfmrc' (did you mean 'dfmrac'?)",
        f"{path}:5: controllers.2.gamma: required key missing",
        f"{path}:6: controllers.3.kind: required key missing",
        f"{path}:7: amplitude: Input should be a valid number, unable to parse string as a number (got 'big')",
        f"{path}:7: amplitude: Input should be a valid list (got 'big')",
    ]
    assert format_validation_error(info.value, str(path), lines, data=data) == expected


def test_valid_keys_from_model():
    keys = valid_keys_from_model(Experiment)
    assert keys == {
        (): ["seed", "reference", "controllers"],
        ("reference",): ["amplitude_m", "frequency_hz"],
        ("controllers", "*"): ["name", "gains"],
    }
    assert valid_keys_from_model(Tagged)[("controllers", "*")] == ["kind", "gamma", "gains"]


def test_wildcard_valid_keys_suggest_in_list_items(tmp_path):
    path = write(
        tmp_path, "seed: 1\nreference: {amplitude_m: 1}\ncontrollers:\n  - name: a\n    gain: [1]\n"
    )
    (line,) = validation_lines(path, valid_keys=valid_keys_from_model(Experiment))
    assert line == f"{path}:5: controllers.0.gain: unknown key (did you mean 'gains'?)"
