"""Config errors through the command line: exit 2, the file, the key path and the line on
stderr, one line per problem, no traceback; and the regressions this suite found in the
messages (dotted sweep keys, non-finite and boolean numbers, short tuples, cross-field
errors).

Each broken config is :data:`cli_helpers.BASE_TEXT` with a line replaced or appended.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import (  # tests/integration/cli_helpers.py
    BASE_TEXT,
    SWEEP_KEY,
    assert_config_error,
    assert_ok,
    cli,
    read_manifest,
    read_runs,
    replace_line,
    run_ok,
    sweep_config,
    write_config,
)

# (id, YAML text, "LINE: KEY" expected after "FILE:" (or a tuple of acceptable forms),
#  further substrings)
CONFIG_ERRORS = [
    (
        "yaml_syntax_tab",
        BASE_TEXT + "plant:\n\tmass_kg: 1.0\n",
        "10: YAML syntax error",
        ["'\\t'"],
    ),
    (
        "yaml_syntax_unclosed",
        BASE_TEXT + "plant:\n  saturation: [0.1, 0.2\n",
        "11: YAML syntax error",
        ["line 10"],
    ),
    (
        "unknown_key_suggestion",
        BASE_TEXT + "plant:\n  mas_kg: 1.0\n",
        "10: plant.mas_kg",
        ["unknown key", "did you mean 'mass_kg'"],
    ),
    (
        "unknown_top_level_key",
        BASE_TEXT + "durations_s: 1.0\n",
        "9: durations_s",
        ["did you mean 'duration_s'"],
    ),
    (
        "wrong_type_string",
        BASE_TEXT + "plant:\n  mass_kg: heavy\n",
        "10: plant.mass_kg",
        ["valid number", "'heavy'"],
    ),
    (
        "wrong_type_mapping",
        BASE_TEXT + "plant: 5\n",
        "9: plant",
        ["mapping"],
    ),
    (
        "wrong_type_list",
        BASE_TEXT + "plant:\n  initial_state: zero\n",
        "10: plant.initial_state",
        ["tuple"],
    ),
    (
        "mass_negative",
        BASE_TEXT + "plant:\n  mass_kg: -1\n",
        "10: plant.mass_kg",
        ["greater than 0", "-1"],
    ),
    (
        "sample_time_zero",
        replace_line(3, "sample_time_s: 0"),
        "3: sample_time_s",
        ["greater than 0"],
    ),
    (
        "duration_negative",
        replace_line(2, "duration_s: -0.05"),
        "2: duration_s",
        ["greater than 0"],
    ),
    (
        "saturation_equal",
        BASE_TEXT + "plant:\n  saturation: [0.5, 0.5]\n",
        ("9: plant: saturation", "10: plant.saturation"),
        ["must be <"],
    ),
    (
        "saturation_reversed",
        BASE_TEXT + "plant:\n  saturation: [0.75, -0.4]\n",
        ("9: plant: saturation", "10: plant.saturation"),
        ["must be <"],
    ),
    (
        "q_lqr_negative",
        BASE_TEXT + "design:\n  q_lqr: [1.0, -1.0, 1.0]\n",
        "10: design.q_lqr.1",
        ["greater than or equal to 0"],
    ),
    (
        "r_lqr_zero",
        BASE_TEXT + "design:\n  r_lqr: 0\n",
        "10: design.r_lqr",
        ["greater than 0"],
    ),
    (
        "duplicate_key_nested",
        BASE_TEXT + "plant:\n  mass_kg: 1.0\n  mass_kg: 2.0\n",
        "11: plant.mass_kg",
        ["duplicate key", "line 10", "line 11"],
    ),
    (
        "duplicate_key_top",
        BASE_TEXT + "duration_s: 0.1\n",
        "9: duration_s",
        ["duplicate key", "line 2"],
    ),
    (
        "unknown_preset_lists_valid",
        replace_line(4, "controllers: [pi_sfc, foo]"),
        "4: controllers.1",
        ["'foo'", "'pi_sfc'", "'new_mrac'", "'dfmrac'", "'dfmrac_un'", "'proj_mrac'"],
    ),
    (
        "unknown_preset_suggestion",
        replace_line(4, "controllers: [pi_sfc, dfmrak]"),
        "4: controllers.1",
        ["did you mean 'dfmrac'"],
    ),
    (
        "unknown_preset_mapping",
        replace_line(4, "controllers:\n  - preset: foo"),
        "5: controllers.0.preset",
        ["'foo'", "'dfmrac'"],
    ),
    (
        "unknown_reference_kind",
        replace_line(6, "  kind: sin"),
        "6: reference.kind",
        ["did you mean 'sine'"],
    ),
    (
        "NO_for_number",
        BASE_TEXT + "plant:\n  mass_kg: NO\n",
        "10: plant.mass_kg",
        ["'NO'"],
    ),
    (
        "off_for_number",
        BASE_TEXT + "sensor:\n  noise_std_m: off\n",
        "10: sensor.noise_std_m",
        ["'off'"],
    ),
    (
        "yes_for_number",
        replace_line(8, "  frequency_hz: yes"),
        "8: reference.frequency_hz",
        ["'yes'"],
    ),
    (
        "hex_for_number",
        replace_line(8, "  frequency_hz: 0x10"),
        "8: reference.frequency_hz",
        ["'0x10'"],
    ),
    (
        "gains_count",
        replace_line(4, "controllers: [pi_sfc, {preset: dfmrac, gains: [1.0, 2.0]}]"),
        ("4: controllers.1: gains", "4: controllers.1.gains"),
        ["2 values for 5 features"],
    ),
]


@pytest.mark.parametrize(
    ("text", "where", "needles"),
    [pytest.param(t, w, n, id=i) for i, t, w, n in CONFIG_ERRORS],
)
def test_config_error_names_file_key_and_line(
    tmp_path: Path, text: str, where: str | tuple[str, ...], needles: list[str]
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    alternatives = (where,) if isinstance(where, str) else where
    for args in (["validate", path], ["run", path, "--out", out]):
        result = cli(*args)
        assert_config_error(result, *needles)
        assert any(f"{path}:{w}" in result.stderr for w in alternatives), result.stderr
        # one line per problem, each naming the file
        for line in result.stderr.strip().splitlines():
            assert line.startswith(f"{path}"), line
    assert not out.exists()


def test_missing_required_key(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(BASE_TEXT.split("reference:")[0])
    assert_config_error(cli("validate", path), f"{path}: reference: required key missing")


@pytest.mark.parametrize("command", [["validate"], ["run"], ["design", "--json"]])
def test_missing_file(tmp_path: Path, command: list[str]) -> None:
    path = tmp_path / "does_not_exist.yaml"
    result = cli(command[0], path, *command[1:])
    assert_config_error(result, f"{path}: cannot read config")
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("text", ["", "# only a comment\n", "- a\n- b\n", "just a string\n"])
def test_non_mapping_document(tmp_path: Path, text: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert_config_error(cli("validate", path), str(path), "mapping")


def test_scientific_notation_is_a_float(tmp_path: Path) -> None:
    path = tmp_path / "sci.yaml"
    path.write_text(
        replace_line(3, "sample_time_s: 5e-4").replace("amplitude_m: 1.0e-6", "amplitude_m: 1E-6")
        + "sensor:\n  noise_std_m: 1e-9\n  quantisation_m: 5E-12\n"
    )
    out = tmp_path / "out"
    run_ok(path, out)
    resolved = read_manifest(out)["resolved_config"]
    assert resolved["sample_time_s"] == 5e-4
    assert resolved["reference"]["amplitude_m"] == 1e-6
    assert resolved["sensor"]["noise_std_m"] == 1e-9
    assert resolved["sensor"]["quantisation_m"] == 5e-12
    frame = read_runs(out)
    assert (frame["status"] == "ok").all() and (frame["samples"] == 100).all()


# --------------------------------------------------------------------------------------
# Regressions: bugs found by these tests and fixed in the package
# --------------------------------------------------------------------------------------


def test_set_dotted_sweep_key(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", sweep_config())
    result = cli("run", cfg_path, "--dry-run", "--set", f"sweep.product.{SWEEP_KEY}=[2e-6]")
    assert_ok(result)
    assert "2 runs (2 controllers x 1 scenario)" in result.stdout


@pytest.mark.parametrize(
    "item", ["duration_s=.inf", "plant.external_force_N=.nan", "reference.amplitude_m=.inf"]
)
def test_non_finite_numbers_rejected(tmp_path: Path, item: str) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    assert_config_error(cli("validate", cfg_path, "--set", item), item.split("=")[0])


@pytest.mark.parametrize("item", ["duration_s=true", "seed=true", "plant.external_force_N=true"])
def test_bool_for_number_rejected(tmp_path: Path, item: str) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    assert_config_error(cli("validate", cfg_path, "--set", item), item.split("=")[0])


def test_short_tuple_message(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(BASE_TEXT + "design:\n  q_lqr: [1.0, 1.0]\n")
    result = cli("validate", path)
    assert_config_error(result, f"{path}:10: design.q_lqr")
    assert "required key missing" not in result.stderr


def test_sweep_key_through_scalar_names_file(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", sweep_config([1.0], key=f"{SWEEP_KEY}.x"))
    result = cli("validate", cfg_path)
    assert_config_error(result, str(cfg_path), f"{SWEEP_KEY}.x")


@pytest.mark.parametrize(
    ("text", "where"),
    [
        pytest.param(
            replace_line(4, "controllers: [pi_sfc, {preset: pi_sfc}]"), "4: controllers:", id="dup"
        ),
        pytest.param(
            BASE_TEXT + "plant:\n  saturation: [0.5, 0.5]\n", "10: plant.saturation:", id="sat"
        ),
    ],
)
def test_cross_field_error_names_key_and_line(tmp_path: Path, text: str, where: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = cli("validate", path)
    assert_config_error(result, f"{path}:{where}")
    assert "<root>" not in result.stderr and "(got {" not in result.stderr
