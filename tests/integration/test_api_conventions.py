"""The API's arguments checked and parsed as the CLI's options are, in the API's words.

``jobs=0`` is refused as ``--jobs 0`` is; a string in ``overrides`` is parsed as the text of
``--set KEY=TEXT``; problems name ``overrides["KEY"]`` and ``model=``, not the CLI's flags;
``presets(NAME)`` is one preset; ``load`` reads a results root of several experiments.
"""

from __future__ import annotations

import shutil

import pandas as pd
import pytest
from helpers import cli, tiny_config, write_config  # noqa: I001

import npmdm_cli as npmdm
from npmdm_cli.cli.api_terms import JOBS_MINIMUM, api_wording


@pytest.mark.parametrize("jobs", [0, -2, 1.5, True])
def test_jobs_below_one_or_not_an_integer_is_refused_before_anything_runs(tmp_path, jobs):
    cfg = write_config(tmp_path / "t.yaml", tiny_config())
    with pytest.raises(npmdm.NpmdmError, match=r"^npmdm: jobs=") as info:
        npmdm.run(cfg, jobs=jobs, out=tmp_path / "never")
    assert "\n" not in str(info.value)
    assert not (tmp_path / "never").exists()
    with pytest.raises(npmdm.NpmdmError, match="jobs="):
        npmdm.reproduce(tables=[2], jobs=jobs, results=tmp_path / "r")


def test_jobs_zero_has_the_cli_reason():
    result = cli("run", "configs/sine_sweep.yaml", "--jobs", "0")
    assert result.exit_code == 2
    assert JOBS_MINIMUM in " ".join(result.output.split())
    with pytest.raises(npmdm.NpmdmError, match=JOBS_MINIMUM):
        npmdm.run("configs/sine_sweep.yaml", jobs=0)


def test_overrides_take_python_values_and_the_list_form_cli_text(tmp_path):
    """A mapping's values are Python values: a list is a list (here one gain short of
    dfmrac's five features, so the error is the CLI's), a string stays a string; the list
    form ``["KEY=TEXT"]`` is parsed as ``--set`` parses it."""
    cfg = write_config(tmp_path / "t.yaml", tiny_config())
    result = cli("validate", cfg, "--set", "controllers.1.gains=[1, 2]")
    assert result.exit_code == 2
    for overrides in ({"controllers.1.gains": [1, 2]}, ["controllers.1.gains=[1, 2]"]):
        with pytest.raises(npmdm.NpmdmError) as info:
            npmdm.run(cfg, overrides=overrides, out=tmp_path / "never")
        assert "valid list" not in str(info.value)
        assert info.value.problems == [api_wording(x) for x in result.stderr.strip().splitlines()]
    frame = npmdm.run(cfg, overrides={"metrics.position": "true"}, out=tmp_path / "o")
    assert frame.attrs["manifest"]["resolved_config"]["metrics"]["position"] == "true"


def test_api_messages_name_the_api_arguments_and_cli_ones_the_flags(tmp_path):
    cfg = write_config(tmp_path / "t.yaml", tiny_config())
    result = cli("validate", cfg, "--set", "duration_s=-1")
    assert ": --set duration_s=-1: duration_s:" in result.stderr
    with pytest.raises(npmdm.NpmdmError) as info:
        npmdm.run(cfg, overrides={"duration_s": -1}, out=tmp_path / "never")
    assert ': overrides["duration_s"]=-1: duration_s:' in str(info.value)
    with pytest.raises(npmdm.NpmdmError, match=r"^model=no_such_model: unknown model") as info:
        npmdm.run(cfg, model="no_such_model", out=tmp_path / "never")
    assert "--model" not in str(info.value)


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("a.yaml: --set k.0=1: k: bad", 'a.yaml: overrides["k.0"]=1: k: bad'),
        ("npmdm: --out x: exists", "npmdm: out=x: exists"),
        ("npmdm: --out: empty path", "npmdm: out: empty path"),
        (
            "npmdm: --model m: or `npmdm run CONFIG --model`",
            "npmdm: model=m: or `npmdm run CONFIG --model`",
        ),
        ("npmdm: no flag here --set x", "npmdm: no flag here --set x"),
    ],
)
def test_api_wording_translates_only_labels(line, expected):
    assert api_wording(line) == expected


def test_presets_of_a_name_is_its_row():
    row = npmdm.presets("dfmrac")
    assert isinstance(row, pd.Series) and row.name == "dfmrac"
    assert row["gains"] == npmdm.presets().loc["dfmrac", "gains"]
    with pytest.raises(npmdm.NpmdmError, match="did you mean 'dfmrac'"):
        npmdm.presets("dfmrak")


def test_load_of_a_results_root_concatenates_its_experiments(tmp_path):
    cfg = write_config(tmp_path / "t.yaml", tiny_config(name="one"))
    npmdm.run(cfg, out=tmp_path / "root" / "one")
    shutil.copytree(tmp_path / "root" / "one", tmp_path / "root" / "deep" / "two")
    frame = npmdm.load(tmp_path / "root")
    assert frame.columns[0] == "experiment"
    assert list(frame["experiment"]) == ["deep/two", "deep/two", "one", "one"]
    assert set(frame.attrs["manifests"]) == {"deep/two", "one"}
    single = npmdm.load(tmp_path / "root" / "one")
    assert "experiment" not in single.columns
    pd.testing.assert_series_equal(
        frame.loc[frame["experiment"] == "one", "rmse_nm"].reset_index(drop=True),
        single["rmse_nm"],
    )
    with pytest.raises(npmdm.NpmdmError, match="here or below"):
        npmdm.load(tmp_path / "root" / "one" / "runs")


def test_manifest_records_the_gains_that_ran_and_the_package_s_revision(tmp_path, monkeypatch):
    """A preset's resolved features, gains and omega (Table 12) are in manifest.json and the
    API's attrs, not null; the code version is the package checkout's, from any folder."""
    import json
    import subprocess
    from pathlib import Path

    from npmdm_cli.control.presets import PRESETS

    monkeypatch.chdir(tmp_path)  # not a checkout
    cfg = write_config(tmp_path / "t.yaml", tiny_config())
    frame = npmdm.run(cfg, out=tmp_path / "p")
    on_disk = json.loads((tmp_path / "p" / "manifest.json").read_text())
    for manifest in (frame.attrs["manifest"], on_disk):
        pi, df = manifest["resolved_config"]["controllers"]
        _, features, gains, omega = PRESETS["dfmrac"]
        assert df["features"] == list(features) and df["gains"] == list(gains)
        assert df["omega"] == list(omega)
        assert pi["features"] == [] and pi["gains"] == []
    root = Path(npmdm.__file__).resolve().parents[1]
    if (root / ".git").exists():
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip
        assert on_disk["git_revision"] == head and on_disk["code_source"] == str(root)


def test_only_the_function_s_own_options_are_reworded():
    line = "npmdm: --model machin: unknown model"
    assert api_wording(line, "run") == "npmdm: model=machin: unknown model"
    assert api_wording(line, "tune") == line  # a model of the tuning config, no argument
    assert api_wording("--only: no table 99", "reproduce") == "tables: no table 99"
