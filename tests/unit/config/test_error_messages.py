"""The one-line problems of :mod:`npmdm_cli.config.errors`: ConfigError, format_path,
format_validation_error and its suggestions."""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Annotated, Literal

import pytest
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from yaml_files import write  # tests/unit/config/yaml_files.py

from npmdm_cli.config.errors import (
    ConfigError,
    format_path,
    format_validation_error,
    valid_keys_from_model,
)
from npmdm_cli.config.yaml import load_yaml

# ConfigError and format_path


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


# format_validation_error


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
