"""``--model`` and ``npmdm models`` through real subprocesses, from outside the checkout.

The working directory is a temporary folder, so the shipped models must be found as
package data, never through ./configs.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest
from helpers import (
    TABLE3_TINY,
    cli_cmd,
    read_runs,
    run_cli,
    run_reproduce,
    subprocess_env,
    tiny_config,
    write_config,
)

from npmdm_cli.calibration.registry import OVERLAYS_DIR

CHECKOUT = Path(__file__).resolve().parents[2]
H3 = "controller_defaults.dfmrac.feedforward_offset.0"


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("models")
    assert CHECKOUT not in d.parents
    cfg = tiny_config(name="tiny", duration_s=0.005, controllers=["dfmrac"])
    write_config(d / "tiny.yaml", cfg)
    return d


def _one_line_exit_2(proc) -> str:
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    return lines[0]


@pytest.fixture(scope="module")
def h3_run(work):
    """``npmdm run tiny.yaml --model machine_h3`` (the hypothesis's implementation keys)."""
    proc = run_cli("run", "tiny.yaml", "--model", "machine_h3", cwd=work)
    assert proc.returncode == 0, proc.stderr
    return proc


def test_run_with_model_prints_the_changed_keys_by_part(h3_run):
    out = h3_run.stdout.splitlines()
    assert out[0].startswith("model machine_h3 (hypothesis; ")
    plant, impl = (
        out.index("  plant (physics):"),
        out.index("  implementation (controller, not physics):"),
    )
    assert plant < impl
    assert "    plant.friction_model = 'lugre' (replaces 'stribeck')" in out[plant:impl]
    assert "    sensor.noise_std_m = 5.99931e-10 (replaces 1e-09)" in out[plant:impl]
    assert f"    {H3} = -42.714" in out[impl:]
    assert not any(line.startswith("    controller_defaults") for line in out[plant:impl])


def test_run_with_model_warns_where_the_setup_differs(h3_run):
    warnings = [x for x in h3_run.stderr.splitlines() if x.startswith("warning:")]
    # fitted with the classical DOB at 10 kHz on table10; tiny.yaml has no DOB
    assert warnings == [
        "warning: tiny: dob.kind 'none', but model machine_h3 was fitted under 'classical'"
    ]


def test_run_with_model_has_its_own_folder_manifest_and_column(work, h3_run):
    out = work / "results" / "tiny@machine_h3"
    manifest = json.loads((out / "manifest.json").read_text())
    model = manifest["model"]
    path = OVERLAYS_DIR / "machine_h3.yaml"
    assert model["name"] == "machine_h3"
    assert model["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert model["implementation"][H3] == -42.714
    assert model["plant"]["plant.friction_model"] == "lugre"
    # the implementation key reached the controller
    assert (
        manifest["resolved_config"]["controller_defaults"]["dfmrac"]["feedforward_offset"][0]
        == -42.714
    )
    assert set(read_runs(out)["model"]) == {"machine_h3"}


def test_nominal_run_is_kept_apart_and_another_model_is_refused(work, h3_run):
    proc = run_cli("run", "tiny.yaml", cwd=work)
    assert proc.returncode == 0, proc.stderr
    nominal = work / "results" / "tiny"
    assert set(read_runs(nominal)["model"]) == {"nominal"}
    assert json.loads((nominal / "manifest.json").read_text())["model"] == {"name": "nominal"}
    before = (work / "results" / "tiny@machine_h3" / "runs.csv").read_bytes()
    line = _one_line_exit_2(
        run_cli(
            "run", "tiny.yaml", "--model", "machine", "--out", "results/tiny@machine_h3", cwd=work
        )
    )
    assert "holds the results of model 'machine_h3'" in line
    line = _one_line_exit_2(
        run_cli("run", "tiny.yaml", "--out", "results/tiny@machine_h3", cwd=work)
    )
    assert "holds the results of model 'machine_h3'" in line
    assert (work / "results" / "tiny@machine_h3" / "runs.csv").read_bytes() == before


def test_models_lists_each_shipped_model(work):
    proc = run_cli("models", cwd=work)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert lines[1].split() == ["model", "status", "fitted", "on", "training", "hold-out"]
    assert "--model NAME" in lines[-1]
    lines = lines[2:-1]
    names = [
        "machine",
        "machine_cv_ensemble",
        "machine_cv_h3",
        "machine_ensemble",
        "machine_h3",
        "thesis_simulation",
    ]
    assert [x.split()[0] for x in lines] == names
    assert [x.split()[1] for x in lines] == [
        "hypothesis",
        "ensemble",
        "adopted",
        "ensemble",
        "hypothesis",
        "simulation",
    ]
    assert "x1.08, 108/108 within x2" in lines[0] and "x2.34, 164/366 within x2" in lines[0]
    assert "Tables 4-9 (pi_sfc, old_mrac_machine), machine protocol" in lines[0]
    assert "cross-validated on Tables 16/17, Tables 6/7" in lines[2]
    # the report's words for the same fit: one group per set of columns, pairs as "18/19"
    assert "Tables 14-17 (old_mrac_machine, new_mrac, dfmrac); Tables 18/19 (pi_sfc" in lines[2]
    assert "Tables 2/3 (old_mrac, new_mrac, dfmrac); Table 13 (mrac_un, dfmrac_un)" in lines[5]


def test_unknown_model_lists_the_available_ones(work):
    line = _one_line_exit_2(run_cli("run", "tiny.yaml", "--model", "machin", cwd=work))
    assert (
        "unknown model (available: machine, machine_cv_ensemble, machine_cv_h3, machine_ensemble, machine_h3, thesis_simulation)"
        in line
    )
    assert "did you mean 'machine'?" in line
    line = _one_line_exit_2(run_cli("reproduce", "--only", "2", "--model", "thesis_sim", cwd=work))
    assert "did you mean 'thesis_simulation'?" in line


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: bad\nset:\n  plant.k_atg: 90.0\n", "set: not an overlay key"),
        (f"name: bad\nplant:\n  {H3}: 1.0\n", "belong under implementation:"),
        ("name: bad\nplant: {plant.k_atg: 90.0\n", "bad.yaml"),
    ],
    ids=["outside the parts", "wrong part", "unparsable"],
)
def test_bad_overlay_file_is_one_line(work, text, message):
    (work / "bad.yaml").write_text(text)
    line = _one_line_exit_2(run_cli("run", "tiny.yaml", "--model", "bad.yaml", cwd=work))
    assert message in line
    assert not (work / "results" / "tiny@bad").exists()


def test_a_path_to_an_overlay_file_still_works(work):
    (work / "mine.yaml").write_text("name: mine\nstatus: hypothesis\nplant: {plant.k_atg: 90.0}\n")
    proc = run_cli("run", "tiny.yaml", "--model", "mine.yaml", "--dry-run", cwd=work)
    assert proc.returncode == 0, proc.stderr
    assert "    plant.k_atg = 90 (replaces " in proc.stdout


def test_models_ship_as_package_data(tmp_path):
    """What setuptools installs (pyproject's package-data) carries the models: `npmdm models`
    and `run --model` from a copy built with build_py, outside the checkout."""
    import shutil
    import subprocess
    import sys

    pytest.importorskip("setuptools")
    src = tmp_path / "src"
    shutil.copytree(
        CHECKOUT / "npmdm_cli", src / "npmdm_cli", ignore=shutil.ignore_patterns("__pycache__")
    )
    shutil.copy(CHECKOUT / "pyproject.toml", src / "pyproject.toml")
    shutil.copy(CHECKOUT / "README.md", src / "README.md")
    lib = tmp_path / "lib"
    build = [sys.executable, "-c", "from setuptools import setup; setup()", "-q", "build_py"]
    done = subprocess.run([*build, "--build-lib", lib], cwd=src, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (lib / "npmdm_cli" / "calibration" / "overlays").iterdir()) == [
        "machine.yaml",
        "machine_cv_ensemble.yaml",
        "machine_cv_h3.yaml",
        "machine_ensemble.yaml",
        "machine_h3.yaml",
        "thesis_simulation.yaml",
    ]
    cwd = tmp_path / "elsewhere"
    write_config(cwd / "tiny.yaml", tiny_config(name="tiny", duration_s=0.005))
    env = {**subprocess_env(), "PYTHONPATH": str(lib)}
    for args in (["models"], ["run", "tiny.yaml", "--model", "machine", "--dry-run"]):
        proc = subprocess.run(cli_cmd(*args), cwd=cwd, env=env, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        assert "machine" in proc.stdout and str(CHECKOUT) not in proc.stdout


def test_reproduce_with_model_prints_warns_and_records(tmp_path):
    """``reproduce --model machine_h3`` on a one-config catalogue (Table 3's set-up,
    shortened): the changed keys before any run, the DOB warning, the model's own folder."""
    configs = tmp_path / "catalogue"
    write_config(configs / "table03_noise_sim.yaml", TABLE3_TINY)
    results = tmp_path / "results"
    proc = run_reproduce(
        "--configs", configs, "--only", "3", "--results", results,
        "--model", "machine_h3", cwd=tmp_path,
    )  # fmt: skip
    out = proc.stdout.splitlines()
    assert out[0].startswith("model machine_h3 (hypothesis; ")
    assert out.index("  plant (physics):") < out.index(
        "  implementation (controller, not physics):"
    )
    assert f"    {H3} = -42.714" in out
    warning = "warning: table03_noise_sim: dob.kind 'none', but model machine_h3 was fitted under 'classical'"
    assert warning in proc.stdout + proc.stderr
    own = results / "models" / "machine_h3" / "table03_noise_sim"
    manifest = json.loads((own / "manifest.json").read_text())
    assert manifest["model"]["name"] == "machine_h3"
    assert manifest["model"]["implementation"][H3] == -42.714
    assert set(read_runs(own)["model"]) == {"machine_h3"}
    assert set(read_runs(results / "table03_noise_sim")["model"]) == {"nominal"}


def test_a_hold_out_score_names_the_tables_its_structure_was_chosen_by():
    """machine's hold-out cells include the adaptive columns of Tables 4/5 and 8/9 its dv
    placement was chosen after reading: the score says so (machine_h3: Table 9)."""
    from npmdm_cli.cli.models import model_rows

    rows = {r[0]: r for r in model_rows()}
    assert rows["machine"][4].endswith(
        "; its structure was chosen after looking at Tables 4/5, 8/9"
    )
    assert rows["machine_h3"][4] == "not scored; its structure was chosen after looking at Table 9"
    assert "looking at" not in rows["thesis_simulation"][4]
