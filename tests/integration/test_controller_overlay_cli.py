"""A tuned controller on a machine model through real subprocesses: ``npmdm reproduce
--controller-overlay F --model M`` and ``npmdm run CONFIG --controller-overlay F --model M``.

A one-config catalogue (Table 3's set-up, shortened), a model that changes the sensor
noise only, and an overlay whose DFMRAC gains are far from Table 12's: the tuned runs land
in their own folders, only the DFMRAC rows change, and run and reproduce agree.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml
from helpers import run_cli, run_reproduce, tiny_model_catalogue

#: Table 12's DFMRAC Gamma is (10, 10, 1e3, 1e2, 1e2); these are a hundred times larger.
TUNED = {
    "name": "fast",
    "status": "tuned",
    "controller": {"preset": "dfmrac", "gains": [1e3, 1e3, 1e5, 1e4, 1e4]},
}
METRICS = ["rmse_nm", "max_error_nm"]


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    d = tiny_model_catalogue(tmp_path_factory.mktemp("tuned_model"))
    (d / "fast.yaml").write_text(yaml.safe_dump(TUNED, sort_keys=False))
    return d


def _rows(path: Path) -> pd.DataFrame:
    frame = pd.read_csv(path)
    return frame.set_index("controller")[METRICS]


@pytest.fixture(scope="module")
def reproduced(work):
    proc = run_reproduce(
        "--configs", "configs", "--only", "3", "--model", "quiet",
        "--controller-overlay", "fast.yaml", cwd=work,
    )  # fmt: skip
    return proc


def test_reproduce_runs_the_tuned_controller_on_the_model_in_its_own_folder(work, reproduced):
    root = work / "results" / "reproduction+fast"
    runs = pd.read_csv(root / "models" / "quiet" / "table03_noise_sim" / "runs.csv")
    assert set(runs["model"]) == {"quiet"}
    assert (root / "table03_noise_sim" / "runs.csv").is_file()  # the nominal, tuned too
    assert (root / "models" / "side_by_side.csv").is_file()
    assert not (work / "results" / "reproduction").exists()
    assert "controller overlay fast (tuned): dfmrac tuned in 1 of 1 experiments" in (
        reproduced.stdout
    )
    # judged neither under the nominal model nor under quiet (its manifest names the overlay)
    why = "not judged: table03_noise_sim ran with the tuned controller fast (--controller-overlay)"
    assert reproduced.stdout.count(why) == 2
    model = json.loads(
        (root / "models" / "quiet" / "table03_noise_sim" / "manifest.json").read_text()
    )
    assert model["controller_overlay"] == "fast"


def test_run_and_reproduce_give_the_tuned_controller_on_the_model_alike(work, reproduced):
    """Only the DFMRAC rows move against the model's untuned run, and ``run`` with the
    same model and overlay gives the same numbers as ``reproduce``."""
    proc = run_cli(
        "run", "configs/table03_noise_sim.yaml", "--model", "quiet",
        "--controller-overlay", "fast.yaml", cwd=work,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    tuned = _rows(work / "results" / "table03_noise_sim@quiet+fast" / "runs.csv")
    proc = run_cli("run", "configs/table03_noise_sim.yaml", "--model", "quiet", cwd=work)
    assert proc.returncode == 0, proc.stderr
    plain = _rows(work / "results" / "table03_noise_sim@quiet" / "runs.csv")
    pd.testing.assert_series_equal(tuned.loc["old_mrac"], plain.loc["old_mrac"])
    change = (tuned.loc["dfmrac"] / plain.loc["dfmrac"] - 1.0).abs()
    assert (change > 0.01).all(), (tuned, plain)
    root = work / "results" / "reproduction+fast" / "models" / "quiet"
    pd.testing.assert_frame_equal(tuned, _rows(root / "table03_noise_sim" / "runs.csv"))


def test_the_tuned_experiment_paths_win_over_the_model(work):
    """A model that sets the DOB cutoff, an overlay tuned on it that sets another: the
    tuned value is what runs (tune applied the model first), in run and in reproduce."""
    (work / "configs" / "machine" / "dobbed.yaml").write_text(
        "name: dobbed\nimplementation: {dob.kind: classical, dob.cutoff_rad_s: 500.0}\n"
    )
    tuned = {**TUNED, "name": "cut", "experiment": {"dob.cutoff_rad_s": 800.0}}
    (work / "cut.yaml").write_text(yaml.safe_dump(tuned, sort_keys=False))
    run = run_cli(
        "run", "configs/table03_noise_sim.yaml", "--model", "dobbed",
        "--controller-overlay", "cut.yaml", cwd=work,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    run_reproduce(
        "--configs", "configs", "--only", "3", "--model", "dobbed",
        "--controller-overlay", "cut.yaml", cwd=work,
    )  # fmt: skip
    for folder in (
        work / "results" / "table03_noise_sim@dobbed+cut",
        work / "results" / "reproduction+cut" / "models" / "dobbed" / "table03_noise_sim",
    ):
        manifest = json.loads((folder / "manifest.json").read_text())
        assert manifest["resolved_config"]["dob"]["kind"] == "classical", folder
        assert manifest["resolved_config"]["dob"]["cutoff_rad_s"] == 800.0, folder


def test_an_ensemble_runs_every_member_with_the_tuned_controller(work, reproduced):
    """``--model ENSEMBLE``: each member under ``models/<member>/`` with the tuned DFMRAC
    (the quiet member's rows are those of ``--model quiet``), then the band."""
    run_reproduce(
        "--configs", "configs", "--only", "3", "--model", "duo",
        "--controller-overlay", "fast.yaml", "--results", "ens", cwd=work,
    )  # fmt: skip
    models = work / "ens" / "models"
    quiet = work / "results" / "reproduction+fast" / "models" / "quiet"
    pd.testing.assert_frame_equal(
        _rows(models / "quiet" / "table03_noise_sim" / "runs.csv"),
        _rows(quiet / "table03_noise_sim" / "runs.csv"),
    )
    assert set(pd.read_csv(models / "loud" / "table03_noise_sim" / "runs.csv")["model"]) == {"loud"}
    assert (models / "duo" / "band.csv").is_file()
