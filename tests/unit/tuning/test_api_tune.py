"""``npmdm.tune(config)``: the command's tuning from Python, its errors as the CLI's."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

import npmdm_cli as npmdm
from npmdm_cli.cli import app
from npmdm_cli.config.controller_overlay import read_controller_overlay


def test_tune_returns_the_comparison_and_writes_the_overlay(workdir):
    frame = npmdm.tune(workdir / "tiny_tune.yaml", results=workdir / "results", budget=2)
    doc = frame.attrs["tune"]
    assert doc["status"] == "finished" and doc["n_evaluations"] == 2
    assert set(frame["group"]) == {"training", "held_out"}
    assert set(frame["metric"]) == {"rmse_nm", "max_error_nm"}
    assert frame.attrs["out"] == str(workdir / "results" / "tiny_tune")
    ov = read_controller_overlay(frame.attrs["overlay"])
    assert ov.name == "tiny_tune" and ov.status == "tuned"
    assert ov.controller["gains"][2] == doc["parameters"]["gains.2"]


@pytest.mark.parametrize(
    "broken",
    [
        ("gains.2: {bounds", "gians.2: {bounds"),  # an unknown path, with "did you mean"
        ("models: [nominal]}", "models: [machin]}"),  # an unknown model
    ],
    ids=["unknown path", "unknown model"],
)
def test_a_bad_tuning_is_the_cli_line(workdir, tuning_yaml, broken):
    path = workdir / "bad.yaml"
    path.write_text(tuning_yaml().replace(*broken, 1))
    with pytest.raises(npmdm.NpmdmError) as err:
        npmdm.tune(path, results=workdir / "results")
    res = CliRunner().invoke(app, ["tune", str(path), "--results", str(workdir / "results")])
    assert res.exit_code == 2
    assert err.value.problems == [x for x in res.output.splitlines() if x.strip()]
    assert len(err.value.problems) == 1
    assert not (workdir / "results" / "tiny_tune").exists()
