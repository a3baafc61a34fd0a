"""Tests for :mod:`npmdm_cli.study.matrix`: sweeps through the one setter, their errors,
run keys, and the limits a scenario is checked against at validation."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from npmdm_cli import fingerprint
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import PathError, apply_override, set_path
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.engine.codes import N_TRACE
from npmdm_cli.study import matrix
from npmdm_cli.util import run_size

BASE = """\
name: t
duration_s: 1.0
controllers: [pi_sfc, new_mrac]
reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 1.0}
"""


def expand_text(tmp_path: Path, text: str, sets: list[str] = ()) -> list[matrix.Run]:
    path = tmp_path / "c.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    raw, lines = load_yaml(path)
    for item in sets:
        key, value = item.split("=", 1)
        apply_override(raw, key, value, lines)
    return matrix.expand(raw, "c.yaml", lines)


def problems(tmp_path: Path, text: str, sets: list[str] = ()) -> list[str]:
    with pytest.raises(ConfigError) as info:
        expand_text(tmp_path, text, sets)
    return info.value.problems


def test_one_dotted_setter():
    assert not hasattr(matrix, "set_dotted")
    data = {"reference": {"waypoints_m": [1.0, 2.0]}, "controllers": ["dfmrac"]}
    assert set_path(data, "reference.waypoints_m.1", 3.0) == ("reference", "waypoints_m", 1)
    assert set_path(data, "plant.friction.coulomb_N", 1.0) == ("plant", "friction", "coulomb_N")
    assert set_path(data, "controllers.0.gains", [1]) == ("controllers", 0, "gains")
    assert data["controllers"] == [{"preset": "dfmrac", "gains": [1]}]
    assert data["plant"] == {"friction": {"coulomb_N": 1.0}}
    with pytest.raises(PathError, match="index 5 is out of range"):
        set_path(data, "reference.waypoints_m.5", 1.0)


def test_sweep_values_are_set_like_set(tmp_path):
    runs = expand_text(
        tmp_path,
        BASE + "sweep:\n  product:\n    reference.amplitude_m: [1.0e-7, 2.0e-7]\n",
    )
    assert [r.scenario.reference.amplitude_m for r in runs] == [1e-7, 1e-7, 2e-7, 2e-7]
    assert len({r.key for r in runs}) == 4
    # common random numbers: the noise seed does not depend on the amplitude
    assert len({r.noise_seed for r in runs}) == 1


def test_sweep_index_out_of_range_is_a_config_error(tmp_path):
    text = BASE.replace(
        "reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 1.0}",
        "reference: {kind: multi_step, waypoints_m: [1.0e-3, 0.0]}",
    )
    text += "sweep:\n  product:\n    reference.waypoints_m.5: [1.0e-3]\n"
    assert problems(tmp_path, text) == [
        "c.yaml:7: sweep.product.reference.waypoints_m.5: index 5 is out of range for "
        "reference.waypoints_m (length 2)"
    ]


def test_sweep_over_an_unknown_key_gets_its_line_and_a_suggestion(tmp_path):
    text = BASE + "sweep:\n  product:\n    reference.amplitud_m: [1.0e-7]\n"
    assert problems(tmp_path, text) == [
        "c.yaml:7: reference.amplitud_m: unknown key (did you mean 'amplitude_m'?) "
        "(with sweep reference.amplitud_m=1e-07)"
    ]


@pytest.mark.parametrize(
    ("sweep", "fragment"),
    [
        (
            "  product:\n    reference.amplitude_m: [1.0e-7, 1.0e-7]\n",
            "c.yaml:7: sweep.product.reference.amplitude_m: 1e-07 is given twice (items 0 and 1)",
        ),
        (
            "  zip:\n    reference.amplitude_m: [1.0e-7, 2.0e-7, 1.0e-7]\n"
            "    reference.frequency_hz: [1.0, 2.0, 1.0]\n",
            "c.yaml:7: sweep.zip.reference.amplitude_m: [1e-07,1.0] is given twice (items 0 and 2)",
        ),
        (  # the same value spelled twice (1 and 1.0): caught as the same run
            "  zip:\n    reference.amplitude_m: [1.0e-7, 2.0e-7, 1.0e-7]\n"
            "    reference.frequency_hz: [1, 2, 1.0]\n",
            "c.yaml:5: sweep: reference.amplitude_m=1e-07, reference.frequency_hz=1 and "
            "reference.amplitude_m=1e-07, reference.frequency_hz=1.0 are the same run",
        ),
    ],
)
def test_duplicate_sweep_values_are_refused(tmp_path, sweep, fragment):
    (line,) = problems(tmp_path, BASE + "sweep:\n" + sweep)
    assert line.startswith(fragment)


def test_set_problems_name_the_set_argument(tmp_path):
    text = BASE + "design:\n  parameters: table1\n"
    assert problems(tmp_path, text, ["design.r_lqr=0"]) == [
        "c.yaml: --set design.r_lqr=0: design.r_lqr: Input should be greater than 0 (got 0)"
    ]
    (line,) = problems(tmp_path, text, ["controllers.1.gains=[1, 1]"])
    assert line.startswith(
        "c.yaml: --set controllers.1.gains=[1, 1]: controllers.1.gains: 2 values"
    )


def test_readme_override_example_works_on_a_controller_given_by_name(tmp_path):
    runs = expand_text(tmp_path, BASE, ["controllers.1.gains=[1,1,1,1,1]"])
    assert runs[1].ctrl.gains == [1.0] * 5
    assert runs[1].controller == "new_mrac"


def test_run_keys_do_not_depend_on_the_controller_shorthand(tmp_path):
    by_name = expand_text(tmp_path, BASE)
    spelled = expand_text(
        tmp_path, BASE.replace("[pi_sfc, new_mrac]", "[pi_sfc, {preset: new_mrac}]")
    )
    assert [r.key for r in by_name] == [r.key for r in spelled]


@pytest.mark.parametrize(
    ("setting", "fragment"),
    [
        ("reference.amplitude_m=1", "reaches 1 m, beyond plant.position_bound_m 0.1 m"),
        ("reference.frequency_hz=8000", "8000 Hz is at or above the Nyquist frequency 5000 Hz"),
        ("reference.frequency_hz=5000", "at or above the Nyquist frequency"),
        ("reference.amplitude_m=1.5e-2", "beyond its reach [-3.6, 6.75] N"),
        ("reference.offset_m=-1.2e-2", "reference.offset_m: needs -4.2 N"),
        ("duration_s=1e9", "is 1e+13 samples; a run holds at most 1e+09"),
        ("name=" + "n" * 256, "name: is 256 bytes long; a file name holds at most 255"),
    ],
)
def test_scenarios_outside_the_limits_are_config_errors(tmp_path, setting, fragment):
    (line,) = problems(tmp_path, BASE, [setting])
    assert line.startswith(f"c.yaml: --set {setting[:60]}")
    assert fragment in line


def test_reference_limits_are_per_swept_scenario(tmp_path):
    text = BASE + "sweep:\n  product:\n    reference.frequency_hz: [1.0, 6000.0]\n"
    (line,) = problems(tmp_path, text)
    assert line.startswith("c.yaml:7: reference.frequency_hz: 6000 Hz is at or above")
    assert line.endswith("(with sweep reference.frequency_hz=6000.0)")


def test_memory_estimate_matches_the_trace_layout():
    assert run_size.TRACE_COLUMNS >= N_TRACE
    # 300 s at 10 kHz, traces every 100 samples: the longest shipped run
    need = run_size.run_memory_bytes(300.0, 1e-4) + run_size.trace_memory_bytes(
        300.0, 1e-4, 12, 100
    )
    assert need < 0.3 * 2**30


def test_a_long_run_with_a_scenario_is_held_whole_and_refused_past_the_budget(tmp_path):
    """Scenario runs are not streamed (their recovery metrics need the whole error)."""
    text = BASE + (
        "scenario:\n  events:\n    - {kind: plant, at_s: 0.5, parameter: mass_kg, value: 2.0}\n"
    )
    assert expand_text(tmp_path, BASE, ["duration_s=3000"])  # no scenario: streamed
    (line,) = problems(tmp_path, text, ["duration_s=3000"])
    assert "about 2.68 GiB per run; the budget is 2 GiB" in line


def test_one_source_hash():
    assert fingerprint.source_hash(*matrix.NUMERICAL_SOURCES) == matrix.CODE_FINGERPRINT
    # the numerical code is in the key; the report code (which only reads records) is not
    assert {"engine", "models", "control", "study"} <= set(matrix.NUMERICAL_SOURCES)
    assert "report" not in matrix.NUMERICAL_SOURCES
    assert fingerprint.source_hash("engine") != fingerprint.source_hash("models")
    assert fingerprint.source_hash("no_such_folder") == fingerprint.source_hash("no_such_too")


VELOCITY_SEGMENTS = """\
name: t
duration_s: 40.0
controllers: [pi_sfc]
plant: {parameters: table10, sign: exact}
reference: {kind: velocity_segments, stroke_m: [3.75e-3, 5.25e-3]}
"""


def test_velocity_segments_are_checked_against_the_bound_and_the_reach(tmp_path):
    """The identification reference's stroke ends are its rest positions (config.references)."""
    assert expand_text(tmp_path, VELOCITY_SEGMENTS)  # the shipped stroke is reachable
    (line,) = problems(tmp_path, VELOCITY_SEGMENTS, ["reference.stroke_m=[0.2,0.3]"])
    assert "reference.stroke_m: reaches 0.3 m, beyond plant.position_bound_m" in line
    (line,) = problems(tmp_path, VELOCITY_SEGMENTS, ["reference.stroke_m=[1.0e-3,2.5e-2]"])
    assert "reference.stroke_m: needs" in line and "beyond its reach" in line
