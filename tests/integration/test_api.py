"""The Python API (``import npmdm_cli as npmdm``) against the command line it mirrors.

Same results as ``npmdm run`` / ``npmdm presets``, the same one-line messages for bad
input (raised as :class:`npmdm_cli.NpmdmError`), and an ``import npmdm_cli`` that loads
neither numpy nor pandas.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from helpers import cli, read_runs, tiny_config, write_config  # noqa: I001

import npmdm_cli as npmdm
from npmdm_cli.cli.api_terms import api_wording
from npmdm_cli.control.presets import PRESETS

REPO = Path(__file__).resolve().parents[2]


def test_import_is_lazy_and_exports_the_api():
    code = (
        "import sys, npmdm_cli as npmdm; "
        "assert callable(npmdm.run) and issubclass(npmdm.NpmdmError, Exception); "
        "print(sorted(m for m in ('numpy', 'pandas', 'numba', 'pydantic') if m in sys.modules))"
    )
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert proc.stdout.strip() == "[]"
    assert {"run", "load", "presets", "reproduce", "NpmdmError"} <= set(dir(npmdm))
    with pytest.raises(AttributeError):
        npmdm.no_such_thing  # noqa: B018


def test_run_returns_the_runs_csv_frame_and_load_reads_it_back(tmp_path):
    cfg = write_config(tmp_path / "tiny.yaml", tiny_config())
    frame = npmdm.run(cfg, overrides={"reference.frequency_hz": 10.0}, out=tmp_path / "api")
    assert isinstance(frame, pd.DataFrame)
    assert list(frame["controller"]) == ["pi_sfc", "dfmrac"]
    assert (frame["status"] == "ok").all()
    assert frame.attrs["manifest"]["resolved_config"]["reference"]["frequency_hz"] == 10.0
    via_cli = cli("run", cfg, "--out", tmp_path / "cli", "--set", "reference.frequency_hz=10.0")
    assert via_cli.exit_code == 0, via_cli.output
    expected = read_runs(tmp_path / "cli")
    pd.testing.assert_series_equal(frame["rmse_nm"], expected["rmse_nm"], rtol=1e-12)
    loaded = npmdm.load(tmp_path / "api")
    pd.testing.assert_series_equal(loaded["rmse_nm"], frame["rmse_nm"])
    assert loaded.attrs["manifest"]["experiment"] == frame.attrs["manifest"]["experiment"]


def test_run_takes_a_dict_config(tmp_path):
    frame = npmdm.run({**tiny_config(), "name": "from_dict"}, out=tmp_path / "d")
    assert frame.attrs["manifest"]["experiment"] == "from_dict"
    assert (frame["status"] == "ok").all()


@pytest.mark.parametrize(
    ("cfg", "sets"),
    [
        (tiny_config(controllers=[{"preset": "dfmrac", "gains": 2.0}]), []),
        (tiny_config(controllers=["dfmrak"]), []),
        (tiny_config(), ["duration_s=-1"]),
        (tiny_config(), ["no_such_key=1"]),
    ],
)
def test_run_raises_the_cli_message(tmp_path, cfg, sets):
    path = write_config(tmp_path / "bad.yaml", cfg)
    args = [a for s in sets for a in ("--set", s)]
    result = cli("validate", path, *args)
    assert result.exit_code == 2
    with pytest.raises(npmdm.NpmdmError) as info:
        npmdm.run(path, overrides=sets, out=tmp_path / "never")
    # the CLI's lines, its `--set KEY` worded `overrides["KEY"]`
    assert info.value.problems == [api_wording(x) for x in result.stderr.strip().splitlines()]
    assert ("--set" in result.stderr) == bool(sets) and "--set" not in str(info.value)
    assert not (tmp_path / "never").exists()


def test_load_of_a_folder_without_results_is_an_npmdm_error(tmp_path):
    with pytest.raises(npmdm.NpmdmError, match="no runs.csv"):
        npmdm.load(tmp_path)


def test_presets_frame_matches_table_12():
    frame = npmdm.presets()
    assert list(frame.index) == list(PRESETS)
    assert frame.loc["dfmrac", "gains"] == list(PRESETS["dfmrac"][2])
    assert frame.loc["e_mrac", "parameters"] == {"mu": 1.0e6}
    assert frame.loc["of_mrac", "observer"] and not frame.loc["new_mrac", "observer"]


def test_reproduce_unknown_table_is_the_cli_message(tmp_path):
    result = cli("reproduce", "--only", "99", "--results", tmp_path / "r")
    assert result.exit_code == 2
    with pytest.raises(npmdm.NpmdmError) as info:
        npmdm.reproduce(tables=[99], results=tmp_path / "r")
    assert result.stderr.startswith("npmdm: --only: no catalogue config")
    assert str(info.value) == result.stderr.strip().replace("--only", "tables", 1)


def test_run_refuses_an_ensemble_in_one_line():
    with pytest.raises(npmdm.NpmdmError, match="an ensemble; run each member") as err:
        npmdm.run(
            Path(__file__).resolve().parents[2] / "configs" / "table02_sine_sim.yaml",
            model="machine_ensemble",
        )
    assert "\n" not in str(err.value)


def test_run_with_a_controller_overlay_is_the_cli_run(tmp_path, monkeypatch):
    """``controller_overlay=`` gives the tuned controller the CLI's ``--controller-overlay``
    gives (same metrics), in the CLI's folder ``results/<name>+<overlay>``."""
    monkeypatch.chdir(tmp_path)
    dob = {"kind": "classical", "cutoff_rad_s": 1000.0}
    config = write_config(tmp_path / "c.yaml", tiny_config(name="ov", dob=dob))
    overlay = {
        "name": "fast",
        "controller": {"preset": "dfmrac", "gains": [50.0, 50.0, 2000.0, 100.0, 100.0]},
        "experiment": {"dob.cutoff_rad_s": 800.0},
    }
    write_config(tmp_path / "fast.yaml", overlay)
    frame = npmdm.run(config, controller_overlay=tmp_path / "fast.yaml")
    assert Path(frame.attrs["out"]) == Path("results") / "ov+fast"
    result = cli("run", config, "--controller-overlay", tmp_path / "fast.yaml", "--out", "c")
    assert result.exit_code == 0, result.output
    cli_rows = read_runs(tmp_path / "c").set_index("controller")
    api_rows = frame.set_index("controller")
    # runs.csv keeps 10 significant digits
    assert api_rows.loc["dfmrac", "rmse_nm"] == pytest.approx(
        cli_rows.loc["dfmrac", "rmse_nm"], rel=1e-9
    )
    plain = npmdm.run(config, out=tmp_path / "plain").set_index("controller")
    assert plain.loc["dfmrac", "rmse_nm"] != api_rows.loc["dfmrac", "rmse_nm"]
    assert plain.loc["pi_sfc", "rmse_nm"] != api_rows.loc["pi_sfc", "rmse_nm"]  # the DOB cutoff


def test_run_on_a_model_records_it_and_keeps_to_its_folder(tmp_path, monkeypatch):
    """As ``npmdm run --model``: ``results/<name>@<model>``, the model in manifest.json and
    runs.csv, and a folder of another model refused in one line."""
    monkeypatch.chdir(tmp_path)
    config = write_config(tmp_path / "c.yaml", tiny_config(name="m", controllers=["pi_sfc"]))
    frame = npmdm.run(config, model="machine_cv_h3")
    assert Path(frame.attrs["out"]) == Path("results") / "m@machine_cv_h3"
    assert frame.attrs["manifest"]["model"]["name"] == "machine_cv_h3"
    assert set(read_runs(Path(frame.attrs["out"]))["model"]) == {"machine_cv_h3"}
    npmdm.run(config, out=tmp_path / "nominal")
    with pytest.raises(npmdm.NpmdmError, match="model") as err:
        npmdm.run(config, model="machine_cv_h3", out=tmp_path / "nominal")
    assert "\n" not in str(err.value)
