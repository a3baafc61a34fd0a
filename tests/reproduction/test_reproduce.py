"""``npmdm reproduce``: the catalogue runs, reports, claims, and ``--check`` catches drift."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.thesis.runs import CATALOGUE

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def reproduce(tmp_path: Path, *args: str):
    return runner.invoke(
        app,
        [
            "reproduce",
            "--configs",
            str(ROOT / "configs"),
            "--results",
            str(tmp_path / "results"),
            *args,
        ],
    )


def test_catalogue_configs_exist():
    missing = [c for c in CATALOGUE if not (ROOT / "configs" / f"{c}.yaml").exists()]
    assert not missing


def test_subset_matches_the_committed_expectation(tmp_path):
    """Tables 2, 3, 13 (Chapter 4): reproduced within 1 % of configs/expected (exit 0)."""
    result = reproduce(tmp_path, "--only", "2,3,13", "--check")
    assert result.exit_code == 0, result.output
    assert "no regression" in result.output
    rep = pd.read_csv(tmp_path / "results" / "reproduction.csv")
    assert set(rep["table"]) == {2, 3, 13}
    assert (tmp_path / "results" / "claims.csv").exists()
    assert (tmp_path / "results" / "report.html").exists()


def test_check_fails_on_drift(tmp_path):
    """A 5 % change of one expected value is a regression: exit 1 naming the cell."""
    expected = tmp_path / "expected"
    shutil.copytree(ROOT / "configs" / "expected", expected)
    configs = tmp_path / "configs"
    configs.mkdir()
    shutil.copy(ROOT / "configs" / "table02_sine_sim.yaml", configs)
    shutil.copytree(expected, configs / "expected")
    frame = pd.read_csv(configs / "expected" / "reproduction.csv", dtype={"row": str})
    i = frame.index[(frame["table"] == 2) & (frame["metric"] == "rmse_nm")][0]
    frame.loc[i, "simulated"] *= 1.05
    frame.to_csv(configs / "expected" / "reproduction.csv", index=False)
    result = runner.invoke(
        app,
        ["reproduce", "--configs", str(configs), "--results", str(tmp_path / "r"), "--check"],
    )
    assert result.exit_code == 1, result.output
    assert "regression: table02_sine_sim: table 2" in result.output


def test_unknown_table_is_a_usage_error(tmp_path):
    result = reproduce(tmp_path, "--only", "99")
    assert result.exit_code == 2
    result = reproduce(tmp_path, "--only", "two")
    assert result.exit_code == 2
    assert "Traceback" not in result.output
