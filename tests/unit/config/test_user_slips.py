"""Slips a new user made, each one line that names the mistake (and nothing else)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.study.experiment import build_runs

BASE = """\
name: slip
duration_s: 1.0
controllers: [pi_sfc, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 1.0}
"""


def problems(tmp_path: Path, text: str, sets: list[str] | None = None) -> list[str]:
    path = tmp_path / "slip.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        build_runs(path, sets)
    return info.value.problems


def test_a_misspelt_required_key_is_one_line_not_two(tmp_path) -> None:
    found = problems(tmp_path, BASE.replace("duration_s", "duraton_s"))
    assert len(found) == 1, found
    assert "duraton_s: unknown key (did you mean 'duration_s'?)" in found[0]


def test_a_missing_key_nobody_misspelt_is_still_reported(tmp_path) -> None:
    found = problems(tmp_path, BASE.replace("duration_s: 1.0\n", "durable: 1\n"))
    assert any("duration_s: required key missing" in p for p in found), found


def test_set_of_a_swept_key_is_refused_not_ignored(tmp_path) -> None:
    key = "reference.frequency_hz"
    text = BASE + "sweep:\n  product: {reference.frequency_hz: [0.5, 1.0]}\n"
    found = problems(tmp_path, text, [f"{key}=7"])
    assert len(found) == 1
    assert (
        "is swept (sweep.product)" in found[0]
        and "sweep.product.reference.frequency_hz" in found[0]
    )


def test_set_of_a_key_next_to_a_swept_one_is_applied(tmp_path) -> None:
    path = tmp_path / "ok.yaml"
    path.write_text(BASE + "sweep:\n  product: {reference.frequency_hz: [0.5, 1.0]}\n")
    _, cfg, runs, _ = build_runs(path, ["reference.amplitude_m=2e-6"])
    assert {r.scenario.reference.amplitude_m for r in runs} == {2e-6}


def test_a_single_omega_names_the_list_the_preset_expects(tmp_path) -> None:
    found = problems(tmp_path, BASE.replace("dfmrac]", "{preset: dfmrac, omega: 0.5}]"))
    assert len(found) == 1
    assert "expected a list of 5 omega values, one per feature" in found[0]
    assert "npmdm presets dfmrac" in found[0]


def test_a_cross_field_problem_with_a_default_quotes_no_whole_config(tmp_path) -> None:
    found = problems(tmp_path, BASE, ["sample_time_s=1e-3"])
    assert len(found) == 1
    assert "estimator.cutoff_hz:" in found[0] and "Nyquist" in found[0]
    assert "is not in the config: its default" in found[0]
    assert "controllers" not in found[0]  # the config itself is not quoted


@pytest.mark.parametrize("value", ["1mm", "5 s", "2kHz"])
def test_a_number_with_a_unit_gets_the_plain_number_hint(tmp_path, value) -> None:
    found = problems(tmp_path, BASE, [f"reference.amplitude_m={value}"])
    assert "write a plain number in the unit the key's name ends with" in found[0]


def test_a_word_gets_no_unit_hint(tmp_path) -> None:
    found = problems(tmp_path, BASE, ["reference.amplitude_m=abc"])
    assert "plain number" not in found[0]
