"""End-to-end tests of ``npmdm validate``, ``design``, ``report`` and ``version``, and of
``npmdm run`` as a real subprocess (``python -m npmdm_cli.cli`` and the installed script).

Everything else goes through :class:`typer.testing.CliRunner`; the shared sweep run
(``sweep_run``) is in ``conftest.py``, the configs in ``cli_helpers.py``.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from cli_helpers import (  # tests/integration/cli_helpers.py
    AMPLITUDES,
    BASE_TEXT,
    CONTROLLERS,
    SWEEP_KEY,
    assert_config_error,
    assert_no_traceback,
    assert_ok,
    cli,
    read_runs,
    write_config,
)

import npmdm_cli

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
