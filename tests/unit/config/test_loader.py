"""Scalar resolution of :mod:`npmdm_cli.config.yaml`: the strict YAML of the configs.

Errors and line numbers of ``load_yaml`` are in ``test_yaml_errors.py``, ``--set`` in
``test_overrides.py``, the one-line problems in ``test_error_messages.py``.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from yaml_files import load_text, problems_of, write  # tests/unit/config/yaml_files.py

from npmdm_cli.config.overrides import parse_scalar
from npmdm_cli.config.yaml import load_yaml

# Scalar resolution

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


# Property tests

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
