"""End-to-end tests of the ``npmdm`` command line (run, validate, design, report).

Everything goes through :class:`typer.testing.CliRunner` except a few real subprocesses.
Configs are tiny (0.05 s at 10 kHz, two controllers, at most two scenarios), so the whole
file runs in a few seconds once numba's cache is warm.

``minimal_config`` / ``write_config`` are shared with ``tests/test_configs.py``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import assert_no_traceback, cli  # noqa: I001  (tests/integration/helpers.py)

import npmdm_cli
from npmdm_cli.analysis.labels import key_label
from npmdm_cli.analysis.metrics import METRIC_COLUMNS

REPO = Path(__file__).resolve().parents[2]
SWEEP_KEY = "reference.amplitude_m"
AMPLITUDES = [1e-6, 3e-6]
CONTROLLERS = ["pi_sfc", "dfmrac"]
MANIFEST_KEYS = {
    "config_hash",
    "resolved_config",
    "npmdm",
    "numpy",
    "scipy",
    "numba",
    "git_revision",
    "git_dirty",
    "started",
    "finished",
    "sweep_keys",
    "controllers",
    "n_runs",
    "n_computed",
    "n_reused",
    "n_failed",
}
DESIGN_SHAPES = {
    "k": (2,),
    "k_I": (),
    "k_p": (),
    "k_tilde": (3,),
    "poles": (3, 2),  # [real, imag] per pole
    "A_m": (3, 3),
    "B_m": (3,),
    "B_mf": (3, 3),
    "P": (3, 3),
    "K_f": (3,),
}


# --------------------------------------------------------------------------------------
# Shared helpers
# --------------------------------------------------------------------------------------


def minimal_config(**top: Any) -> dict[str, Any]:
    """A small valid config (0.05 s, two controllers, sensor noise on); ``top`` overrides."""
    cfg: dict[str, Any] = {
        "name": "tiny",
        "duration_s": 0.05,
        "sample_time_s": 1e-4,
        "controllers": list(CONTROLLERS),
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "sensor": {"noise_std_m": 1e-9},
    }
    cfg.update(top)
    return cfg


def write_config(path: Path, cfg: dict[str, Any] | None = None, **top: Any) -> Path:
    """Write ``cfg`` (default: ``minimal_config(**top)``) as YAML to ``path``."""
    data = minimal_config(**top) if cfg is None else cfg
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def sweep_config(values: list[Any] | None = None, key: str = SWEEP_KEY, **top: Any) -> dict:
    """``minimal_config`` with a one-key product sweep."""
    return minimal_config(
        sweep={"product": {key: list(AMPLITUDES if values is None else values)}}, **top
    )


def assert_ok(result) -> None:
    assert result.exit_code == 0, f"exit {result.exit_code}\n{result.output}"
    assert_no_traceback(result)


def assert_config_error(result, *needles: str) -> None:
    """Exit 2, no traceback, and every needle on stderr."""
    assert result.exit_code == 2, f"exit {result.exit_code}\n{result.output}"
    assert_no_traceback(result)
    assert result.stderr.strip(), "no message on stderr"
    for needle in needles:
        assert needle in result.stderr, f"{needle!r} not in stderr:\n{result.stderr}"


def read_runs(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "runs.csv", dtype={"run_key": str, "noise_seed": str, "reason": str})


def read_manifest(out: Path) -> dict[str, Any]:
    return json.loads((out / "manifest.json").read_text())


def run_ok(cfg_path: Path, out: Path, *extra: Any):
    result = cli("run", cfg_path, "--out", out, *extra)
    assert_ok(result)
    return result


# --------------------------------------------------------------------------------------
# A shared sweep run (2 amplitudes x 2 controllers), reused by several tests
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def sweep_run(tmp_path_factory) -> tuple[Path, Path, Any]:
    root = tmp_path_factory.mktemp("sweep")
    cfg_path = write_config(root / "sweep.yaml", sweep_config())
    out = root / "out"
    result = run_ok(cfg_path, out)
    return cfg_path, out, result


# --------------------------------------------------------------------------------------
# run
# --------------------------------------------------------------------------------------


def test_run_writes_runs_csv(sweep_run) -> None:
    _, out, result = sweep_run
    assert (out / "runs.csv").is_file()
    assert (out / "runs").is_dir() and len(list((out / "runs").glob("*.json"))) == 4
    frame = read_runs(out)
    cols = list(frame.columns)
    for c in ("run_key", "controller", "status", "reason", SWEEP_KEY, *METRIC_COLUMNS):
        assert c in cols, c
    for c in ("rmse_nm", "max_error_nm", "p95_abs_error_nm"):
        assert c in cols
    assert cols[:5] == ["run_key", "controller", "preset", "status", "reason"]
    assert cols.index(SWEEP_KEY) < cols.index("rmse_nm")
    assert "wall_s" not in cols  # volatile: kept out of runs.csv
    assert len(frame) == 4 and frame["run_key"].is_unique
    assert (frame["status"] == "ok").all()
    assert sorted(frame[SWEEP_KEY].unique()) == AMPLITUDES
    assert sorted(frame["controller"].unique()) == sorted(CONTROLLERS)
    assert frame["run_key"].str.fullmatch(r"[0-9a-f]{16}").all()
    for m in ("rmse_nm", "max_error_nm", "p95_abs_error_nm"):
        assert np.isfinite(frame[m]).all() and (frame[m] > 0).all(), m
    assert (frame["max_error_nm"] >= frame["p95_abs_error_nm"]).all()
    assert (frame["samples"] == 500).all()  # 0.05 s at 1e-4 s
    assert "4 runs (4 computed, 0 reused, 0 failed)" in result.stdout
    # the metric window of every run, right after the metrics (end empty: the run's end)
    t0, t1 = read_manifest(out)["resolved_config"]["metrics"]["window_s"]
    at = cols.index(METRIC_COLUMNS[-1])
    assert cols[at + 1 : at + 3] == ["window_start_s", "window_end_s"]
    assert (frame["window_start_s"] == t0).all()
    assert frame["window_end_s"].isna().all() if t1 is None else (frame["window_end_s"] == t1).all()


def test_run_writes_manifest(sweep_run) -> None:
    import numba
    import scipy

    cfg_path, out, _ = sweep_run
    man = read_manifest(out)
    assert MANIFEST_KEYS <= set(man), MANIFEST_KEYS - set(man)
    assert re.fullmatch(r"[0-9a-f]{64}", man["config_hash"])
    assert man["npmdm"] == npmdm_cli.__version__
    assert man["numpy"] == np.__version__
    assert man["scipy"] == scipy.__version__
    assert man["numba"] == numba.__version__
    rev, dirty = man["git_revision"], man["git_dirty"]
    if rev is None:
        assert dirty is None
    else:
        assert re.fullmatch(r"[0-9a-f]{40}", rev) and isinstance(dirty, bool)
    started = datetime.fromisoformat(man["started"])
    finished = datetime.fromisoformat(man["finished"])
    assert started.tzinfo is not None and started <= finished
    assert man["sweep_keys"] == [SWEEP_KEY]
    assert man["controllers"] == CONTROLLERS
    assert (man["n_runs"], man["n_computed"], man["n_reused"], man["n_failed"]) == (4, 4, 0, 0)
    assert man["config_path"] == str(cfg_path)
    resolved = man["resolved_config"]
    assert resolved["duration_s"] == 0.05
    assert resolved["sensor"]["noise_std_m"] == 1e-9
    assert resolved["reference"]["kind"] == "sine"
    assert [c["preset"] for c in resolved["controllers"]] == CONTROLLERS
    assert resolved["sweep"]["product"] == {SWEEP_KEY: AMPLITUDES}


def test_dry_run_lists_matrix_and_writes_nothing(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    dry_out = tmp_path / "dry"
    result = cli("run", cfg_path, "--dry-run", "--out", dry_out)
    assert_ok(result)
    assert not dry_out.exists()
    keys = read_runs(out)["run_key"].tolist()
    for key in keys:
        assert key in result.stdout
    header = next(line for line in result.stdout.splitlines() if line.startswith("run_key"))
    assert key_label(SWEEP_KEY) in header and SWEEP_KEY not in header  # its unit, not its key
    assert "4 runs (2 controllers x 2 scenarios)" in result.stdout
    # a dry run touches no results (no --out: the default results/<name> is not created)
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        assert_ok(cli("run", cfg_path, "--dry-run"))
        assert not (tmp_path / "results").exists()
    finally:
        os.chdir(cwd)


def test_set_overrides_are_applied(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    out = tmp_path / "out"
    run_ok(
        cfg_path,
        out,
        "--set",
        "duration_s=0.08",
        "--set",
        "reference.amplitude_m=5e-7",
        "--set",
        "controllers=[pi_sfc]",
    )
    frame = read_runs(out)
    assert frame["controller"].tolist() == ["pi_sfc"]
    assert (frame["samples"] == 800).all()
    man = read_manifest(out)
    assert man["resolved_config"]["duration_s"] == 0.08
    assert man["resolved_config"]["reference"]["amplitude_m"] == 5e-7
    assert man["overrides"] == [
        "duration_s=0.08",
        "reference.amplitude_m=5e-7",
        "controllers=[pi_sfc]",
    ]
    # the overrides are part of the config hash
    base = tmp_path / "base"
    run_ok(cfg_path, base)
    assert read_manifest(base)["config_hash"] != man["config_hash"]


@pytest.mark.parametrize(
    ("item", "needles"),
    [
        ("plant.mass_kg=-1", ["plant.mass_kg", "greater than 0"]),
        ("duration_s=NO", ["duration_s", "'NO'"]),
        ("sensor.noise_std_m=off", ["sensor.noise_std_m", "'off'"]),
        ("plant.mas_kg=1", ["plant.mas_kg", "did you mean 'mass_kg'"]),
        ("reference.kind=sin", ["reference.kind", "did you mean 'sine'"]),
        ("design.r_lqr=0", ["design.r_lqr", "greater than 0"]),
        ("controllers.1=dfmrak", ["controllers.1", "did you mean 'dfmrac'"]),
        ("controllers.7=pi_sfc", ["--set controllers.7", "out of range"]),
        ("duration_s", ["--set duration_s", "expected KEY=VALUE"]),
        ("reference.amplitude_m=[1e-6", ["--set reference.amplitude_m", "cannot parse"]),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
@pytest.mark.parametrize("command", ["run", "validate"])
def test_bad_set_value_exits_2_naming_the_key(
    tmp_path: Path, command: str, item: str, needles: list[str]
) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    out = tmp_path / "out"
    extra = ["--out", out] if command == "run" else []
    result = cli(command, cfg_path, "--set", item, *extra)
    assert_config_error(result, *needles)
    assert not out.exists()


def test_set_revalidates_swept_scenarios(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", sweep_config([1.0, 2.0], key="plant.mass_kg"))
    result = cli("validate", cfg_path, "--set", 'sweep.product={"plant.mass_kg": [1.0, -1.0]}')
    assert_config_error(result, str(cfg_path), "plant.mass_kg", "greater than 0", "with sweep")


# --------------------------------------------------------------------------------------
# validate
# --------------------------------------------------------------------------------------


def test_validate_ok(sweep_run) -> None:
    cfg_path, _, _ = sweep_run
    result = cli("validate", cfg_path)
    assert_ok(result)
    assert result.stdout.strip() == f"{cfg_path}: ok (4 runs)"


def test_validate_reports_every_bad_file(tmp_path: Path) -> None:
    good = write_config(tmp_path / "good.yaml")
    bad1 = write_config(tmp_path / "bad1.yaml", duration_s=0)
    bad2 = write_config(tmp_path / "bad2.yaml", durations_s=1.0)
    result = cli("validate", good, bad1, bad2)
    assert_config_error(result, f"{bad1}:2: duration_s:", f"{bad2}:", "durations_s")
    assert f"{good}: ok (2 runs)" in result.stdout


def test_validate_and_run_agree_on_errors(tmp_path: Path) -> None:
    bad = write_config(tmp_path / "bad.yaml", sample_time_s=0)
    for command in (
        ["validate"],
        ["run", "--dry-run"],
        ["design"],
        ["run", "--out", tmp_path / "o"],
    ):
        result = cli(command[0], bad, *command[1:])
        assert_config_error(result, f"{bad}:3: sample_time_s:", "greater than 0")
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------------------
# design
# --------------------------------------------------------------------------------------


def test_design_json_keys_and_shapes(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    result = cli("design", cfg_path, "--json")
    assert_ok(result)
    d = json.loads(result.stdout)
    assert set(DESIGN_SHAPES) <= set(d), set(DESIGN_SHAPES) - set(d)
    for key, shape in DESIGN_SHAPES.items():
        arr = np.asarray(d[key], dtype=float)
        assert arr.shape == shape, (key, arr.shape)
        assert np.isfinite(arr).all(), key
    a_m, p = np.asarray(d["A_m"]), np.asarray(d["P"])
    poles = np.array([complex(re_, im) for re_, im in d["poles"]])
    assert (poles.real < 0).all()
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(a_m)), np.sort_complex(poles))
    np.testing.assert_allclose(p, p.T, rtol=1e-9, atol=1e-12 * np.abs(p).max())
    assert (np.linalg.eigvalsh(p) > 0).all()
    # Eq. (44): A_m^T P + P A_m = -Q with the default Lyapunov Q = I
    np.testing.assert_allclose(a_m.T @ p + p @ a_m, -np.eye(3), atol=1e-3)


def test_design_text_and_set(tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml")
    text = cli("design", cfg_path)
    assert_ok(text)
    for label in ("k_tilde", "k_I", "k_p", "poles", "A_m", "P "):
        assert label in text.stdout
    base = json.loads(cli("design", cfg_path, "--json").stdout)
    heavier = cli("design", cfg_path, "--json", "--set", "design.r_lqr=1e-8")
    assert_ok(heavier)
    assert json.loads(heavier.stdout)["k_I"] != base["k_I"]
    assert_config_error(
        cli("design", cfg_path, "--json", "--set", "design.r_lqr=0"), "design.r_lqr"
    )


# --------------------------------------------------------------------------------------
# report
# --------------------------------------------------------------------------------------


def test_report_writes_tables_and_plot(sweep_run, tmp_path: Path) -> None:
    _, out, _ = sweep_run
    copy = tmp_path / "exp"
    shutil.copytree(out, copy)
    result = cli("--verbose", "report", copy)  # --verbose lists every file written
    assert_ok(result)
    assert f"report: {copy / 'report.html'}" in result.stdout  # always printed
    for metric in ("max_error_nm", "rmse_nm", "p95_abs_error_nm", "p99_abs_error_nm"):
        table_path = copy / "tables" / f"{metric}.csv"
        assert table_path.is_file() and str(table_path) in result.stdout
        table = pd.read_csv(table_path, index_col=0)
        assert table.index.name == SWEEP_KEY
        assert list(table.columns) == CONTROLLERS
        assert table.index.tolist() == AMPLITUDES
        runs = read_runs(copy)
        for c in CONTROLLERS:
            for a in AMPLITUDES:
                want = runs.loc[(runs.controller == c) & (runs[SWEEP_KEY] == a), metric].item()
                assert table.loc[a, c] == pytest.approx(want, rel=1e-9)
    plot = copy / "plots" / "errors.png"
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (copy / "tables" / "failed.csv").exists()
    # the parent directory holds one experiment: report it too
    assert_ok(cli("report", tmp_path))


@pytest.mark.parametrize("kind", ["empty", "missing", "manifest_only"])
def test_report_without_results_exits_2_with_one_line(tmp_path: Path, kind: str) -> None:
    target = tmp_path / "nothing"
    if kind != "missing":
        target.mkdir()
    if kind == "manifest_only":
        (target / "manifest.json").write_text("{}")
    result = cli("report", target)
    assert result.exit_code == 2, result.output
    assert_no_traceback(result)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert str(target) in lines[0]


# --------------------------------------------------------------------------------------
# config errors: exit 2, file + key path + line on stderr, no traceback
# --------------------------------------------------------------------------------------

BASE_TEXT = """\
name: tiny
duration_s: 0.05
sample_time_s: 1.0e-4
controllers: [pi_sfc, dfmrac]
reference:
  kind: sine
  amplitude_m: 1.0e-6
  frequency_hz: 5.0
"""
# Lines 1-8 above; extra text starts at line 9.


def _replace(line_no: int, new: str) -> str:
    lines = BASE_TEXT.splitlines(keepends=True)
    lines[line_no - 1] = new + "\n"
    return "".join(lines)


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
        _replace(3, "sample_time_s: 0"),
        "3: sample_time_s",
        ["greater than 0"],
    ),
    (
        "duration_negative",
        _replace(2, "duration_s: -0.05"),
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
        _replace(4, "controllers: [pi_sfc, foo]"),
        "4: controllers.1",
        ["'foo'", "'pi_sfc'", "'new_mrac'", "'dfmrac'", "'dfmrac_un'", "'proj_mrac'"],
    ),
    (
        "unknown_preset_suggestion",
        _replace(4, "controllers: [pi_sfc, dfmrak]"),
        "4: controllers.1",
        ["did you mean 'dfmrac'"],
    ),
    (
        "unknown_preset_mapping",
        _replace(4, "controllers:\n  - preset: foo"),
        "5: controllers.0.preset",
        ["'foo'", "'dfmrac'"],
    ),
    (
        "unknown_reference_kind",
        _replace(6, "  kind: sin"),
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
        _replace(8, "  frequency_hz: yes"),
        "8: reference.frequency_hz",
        ["'yes'"],
    ),
    (
        "hex_for_number",
        _replace(8, "  frequency_hz: 0x10"),
        "8: reference.frequency_hz",
        ["'0x10'"],
    ),
    (
        "gains_count",
        _replace(4, "controllers: [pi_sfc, {preset: dfmrac, gains: [1.0, 2.0]}]"),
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
        _replace(3, "sample_time_s: 5e-4").replace("amplitude_m: 1.0e-6", "amplitude_m: 1E-6")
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
# a failing run: exit 1, the others still finish and are written
# --------------------------------------------------------------------------------------


def test_failed_run_exits_1_and_others_are_written(tmp_path: Path) -> None:
    bound = "plant.position_bound_m"
    # a reference inside every bound (validate refuses one beyond it); the noise-driven
    # motion (~1e-10 m) still crosses 1e-12 m at run time
    tiny = {"kind": "sine", "amplitude_m": 1e-13, "frequency_hz": 5.0}
    cfg = sweep_config([0.1, 1e-12, 0.05], key=bound, reference=tiny)
    cfg_path = write_config(tmp_path / "c.yaml", cfg)
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out)
    assert result.exit_code == 1, result.output
    assert_no_traceback(result)
    frame = read_runs(out)
    assert len(frame) == 6
    bad = frame[bound] == 1e-12
    assert (frame.loc[bad, "status"] == "failed").all()
    assert (frame.loc[~bad, "status"] == "ok").all()
    reasons = frame.loc[bad, "reason"]
    assert reasons.str.contains("diverged").all() and reasons.str.contains(bound).all()
    assert frame.loc[bad, "rmse_nm"].isna().all()
    assert np.isfinite(frame.loc[~bad, "rmse_nm"]).all()
    man = read_manifest(out)
    assert (man["n_runs"], man["n_failed"]) == (6, 2)
    for key in frame.loc[bad, "run_key"]:
        assert f"failed: {key}" in result.stderr
    # failed records are kept: a rerun recomputes nothing and fails the same way
    again = cli("run", cfg_path, "--out", out)
    assert again.exit_code == 1
    assert read_manifest(out)["n_computed"] == 0
    # the report lists the failures and leaves their cells empty
    assert_ok(cli("report", out))
    failed = pd.read_csv(out / "tables" / "failed.csv")
    assert sorted(failed["run_key"]) == sorted(frame.loc[bad, "run_key"])


# --------------------------------------------------------------------------------------
# determinism
# --------------------------------------------------------------------------------------


def test_same_config_twice_is_byte_identical(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    again = tmp_path / "again"
    run_ok(cfg_path, again)
    assert (again / "runs.csv").read_bytes() == (out / "runs.csv").read_bytes()
    assert read_manifest(again)["config_hash"] == read_manifest(out)["config_hash"]


def test_jobs_1_and_2_are_identical(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    par = tmp_path / "par"
    run_ok(cfg_path, par, "--jobs", "2")
    assert (par / "runs.csv").read_bytes() == (out / "runs.csv").read_bytes()
    assert read_manifest(par)["jobs"] == 2


def test_run_keys_do_not_depend_on_sweep_order(sweep_run, tmp_path: Path) -> None:
    _, out, _ = sweep_run
    rev_path = write_config(tmp_path / "rev.yaml", sweep_config(AMPLITUDES[::-1]))
    rev = tmp_path / "rev"
    run_ok(rev_path, rev)
    fwd_rows, rev_rows = read_runs(out), read_runs(rev)
    assert set(fwd_rows["run_key"]) == set(rev_rows["run_key"])
    assert rev_rows[SWEEP_KEY].tolist()[0] == AMPLITUDES[-1]  # matrix order follows the file
    a = fwd_rows.set_index("run_key").sort_index()
    b = rev_rows.set_index("run_key").sort_index()
    pd.testing.assert_frame_equal(a, b)


def test_noise_seed_shared_unless_the_noise_changes(sweep_run, tmp_path: Path) -> None:
    """Common random numbers: the seed derives from the sensor and the sample time only, so
    every controller and every amplitude of the sweep sees the same noise; changing the
    noise level gives another seed."""
    cfg_path, out, _ = sweep_run
    frame = read_runs(out)
    assert frame["noise_seed"].nunique() == 1
    other = tmp_path / "noisier"
    run_ok(cfg_path, other, "--set", "sensor.noise_std_m=2e-9")
    assert set(read_runs(other)["noise_seed"]).isdisjoint(set(frame["noise_seed"]))


def test_base_seed_changes_noise_seed(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    other = tmp_path / "seed1"
    run_ok(cfg_path, other, "--set", "seed=1")
    a, b = read_runs(out), read_runs(other)
    assert set(a["noise_seed"]).isdisjoint(set(b["noise_seed"]))
    assert set(a["run_key"]).isdisjoint(set(b["run_key"]))


# --------------------------------------------------------------------------------------
# resume and --force
# --------------------------------------------------------------------------------------


def test_resume_computes_only_missing_runs(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    original = (out / "runs.csv").read_bytes()
    records = sorted((out / "runs").glob("*.json"))
    assert len(records) == 4
    records[1].unlink()

    result = run_ok(cfg_path, out)
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (1, 3)
    assert "1 computed, 3 reused" in result.stdout
    assert (out / "runs.csv").read_bytes() == original
    assert records[1].exists()

    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 0
    assert (out / "runs.csv").read_bytes() == original

    run_ok(cfg_path, out, "--force")
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (4, 0)
    assert (out / "runs.csv").read_bytes() == original


def test_resume_recomputes_unreadable_record(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    original = (out / "runs.csv").read_bytes()
    next(iter(sorted((out / "runs").glob("*.json")))).write_text('{"run_key": "trunc')
    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 1
    assert (out / "runs.csv").read_bytes() == original


def test_runs_csv_holds_only_the_current_matrix(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    # a cosmetic change keeps every key; a physical one makes new runs
    run_ok(cfg_path, out, "--set", "description=another wording")
    assert read_manifest(out)["n_computed"] == 0
    run_ok(cfg_path, out, "--set", "duration_s=0.06")
    assert read_manifest(out)["n_computed"] == 4
    frame = read_runs(out)
    assert len(frame) == 4 and (frame["samples"] == 600).all()
    assert len(list((out / "runs").glob("*.json"))) == 8  # old records are kept


# --------------------------------------------------------------------------------------
# real subprocesses
# --------------------------------------------------------------------------------------


def _subprocess_env() -> dict[str, str]:
    env = dict(os.environ)
    env["CI"] = "1"
    return env


def _entry_points() -> list[list[str]]:
    points = [[sys.executable, "-m", "npmdm_cli.cli"]]
    script = shutil.which("npmdm")
    if script is not None:
        points.append([script])
    return points


@pytest.mark.parametrize("entry", _entry_points(), ids=lambda e: Path(e[-1]).name)
def test_subprocess_run_and_bad_config(tmp_path: Path, entry: list[str]) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", controllers=["pi_sfc"])
    out = tmp_path / "out"
    proc = subprocess.run(
        [*entry, "run", str(cfg_path), "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=_subprocess_env(),
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    frame = read_runs(out)
    assert frame["status"].tolist() == ["ok"]
    assert (out / "manifest.json").is_file()

    bad = tmp_path / "bad.yaml"
    bad.write_text(BASE_TEXT + "plant:\n  mass_kg: -1\n")
    proc = subprocess.run(
        [*entry, "run", str(bad), "--out", str(tmp_path / "bad_out")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=_subprocess_env(),
        timeout=300,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    assert f"{bad}:10: plant.mass_kg:" in proc.stderr
    assert not (tmp_path / "bad_out").exists()


def test_version_command() -> None:
    result = cli("version")
    assert_ok(result)
    assert result.stdout.strip() == npmdm_cli.__version__


# --------------------------------------------------------------------------------------
# Regressions: bugs found by this file and fixed in the package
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
            _replace(4, "controllers: [pi_sfc, {preset: pi_sfc}]"), "4: controllers:", id="dup"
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
