"""Strings never become numbers or booleans (pydantic's lax mode would convert them)."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from npmdm_cli.config.schema import ExperimentConfig

BASE = {
    "duration_s": 0.1,
    "controllers": ["pi_sfc", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 1.0},
}


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("duration_s", "0.1", "duration_s: expected a valid number, got a string"),
        ("feedforward", "NO", "feedforward: expected a valid boolean"),
        ("seed", "1", "seed: expected a valid number"),
    ],
)
def test_quoted_or_yes_no_strings_are_rejected(key, value, message):
    with pytest.raises(ValidationError, match=message):
        ExperimentConfig.model_validate({**BASE, key: value})


def test_string_inside_a_number_list_is_rejected():
    ctrl = {"preset": "dfmrac", "gains": ["1e3", 1.0, 1.0, 1.0, 1.0]}
    with pytest.raises(ValidationError, match="gains: expected a valid number"):
        ExperimentConfig.model_validate({**BASE, "controllers": [ctrl]})


def test_names_and_literals_still_take_strings():
    cfg = ExperimentConfig.model_validate(
        {**BASE, "plant": {"substeps": "auto", "sign": "exact"}, "dob": {"kind": "none"}}
    )
    assert cfg.plant.substeps == "auto" and cfg.controllers[0].preset == "pi_sfc"
