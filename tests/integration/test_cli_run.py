"""End-to-end tests of ``npmdm run``: runs.csv, the manifest, ``--dry-run``, ``--set``, and
a failing run (exit 1, the other runs still finish and are written).

Everything goes through :class:`typer.testing.CliRunner`; the shared sweep run
(``sweep_run``) is in ``conftest.py``, the configs in ``cli_helpers.py``.
"""

from __future__ import annotations

import os
import re
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from cli_helpers import (  # tests/integration/cli_helpers.py
    AMPLITUDES,
    CONTROLLERS,
    SWEEP_KEY,
    assert_config_error,
    assert_no_traceback,
    assert_ok,
    cli,
    read_manifest,
    read_runs,
    run_ok,
    sweep_config,
    write_config,
)

import npmdm_cli
from npmdm_cli.analysis.labels import key_label
from npmdm_cli.analysis.metrics import METRIC_COLUMNS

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
