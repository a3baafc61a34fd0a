"""A user's mistake in a calibration config is one line and exit 2, never a traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from calibration_helpers import calibration_yaml
from typer.testing import CliRunner

from npmdm_cli.cli import app

PARAM = "\n  {key}: {{bounds: {bounds}, scale: {scale}}}"
MACHINE_EXP = "\n  - {{config: {config}, tables: {tables}, controllers: {ctrls}}}"


def run_cli(workdir: Path, text: str, *extra: str):
    (workdir / "bad.yaml").write_text(text)
    return CliRunner().invoke(app, ["calibrate", str(workdir / "bad.yaml"), *extra])


CASES = {
    "unknown path": (
        {"parameters": PARAM.format(key="plant.k_atgg", bounds="[30, 1000]", scale="log")},
        "unknown key 'k_atgg' in plant (did you mean 'k_atg'?)",
    ),
    "unknown section": (
        {"parameters": PARAM.format(key="sensr.noise_std_m", bounds="[1, 2]", scale="linear")},
        "unknown key 'sensr'",
    ),
    "a section, not a value": (
        {"parameters": PARAM.format(key="plant.friction", bounds="[1, 2]", scale="linear")},
        "is a section, not a value",
    ),
    "experiment, not model": (
        {"parameters": PARAM.format(key="reference.amplitude_m", bounds="[1, 2]", scale="linear")},
        "defines the experiment, not the model",
    ),
    "empty bounds": (
        {"parameters": PARAM.format(key="plant.k_atg", bounds="[100, 100]", scale="linear")},
        "must be < high",
    ),
    "inverted bounds": (
        {"parameters": PARAM.format(key="plant.k_atg", bounds="[300, 100]", scale="linear")},
        "must be < high",
    ),
    "log of non-positive": (
        {"parameters": PARAM.format(key="sensor.noise_std_m", bounds="[0, 1.0e-9]", scale="log")},
        "a log scale needs positive bounds",
    ),
    "bound the schema refuses": (
        {
            "parameters": PARAM.format(
                key="sensor.noise_std_m", bounds="[-1.0e-9, 1.0e-9]", scale="linear"
            )
        },
        "parameters.sensor.noise_std_m: bound -1e-09",
    ),
    "integer with least_squares": (
        {"parameters": "\n  plant.input_delay_samples: {bounds: [0, 5], integer: true}"},
        "use optimiser.method differential_evolution",
    ),
    "only names no experiment": (
        {"parameters": "\n  sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], only: [table03]}"},
        "parameters.sensor.noise_std_m.only: ['table03'] are not experiments' config",
    ),
    "fixed: unknown path": (
        {"fixed": "\n  plant.k_atgg: 200.0"},
        "fixed.plant.k_atgg: unknown key 'k_atgg' in plant (did you mean 'k_atg'?)",
    ),
    "fixed: also free": (
        {"fixed": "\n  sensor.noise_std_m: 1.0e-9"},
        "fixed: ['sensor.noise_std_m'] are also free parameters",
    ),
    "unknown key": ({"optimizer": "{method: least_squares}"}, "optimizer"),
    "missing column": (
        {
            "experiments": MACHINE_EXP.format(
                config="tiny_noise.yaml", tables="[3]", ctrls="[pi_sfc]"
            )
        },
        "table 3 has no 'pi_sfc' column",
    ),
    "missing table": (
        {
            "experiments": MACHINE_EXP.format(
                config="tiny_noise.yaml", tables="[10]", ctrls="[dfmrac]"
            )
        },
        "table 10: no published cells",
    ),
    "cell the experiment does not produce": (
        {
            "experiments": MACHINE_EXP.format(
                config="tiny_noise.yaml", tables="[13]", ctrls="[mrac_un]"
            )
        },
        "runs no ['mrac_un'] controller",
    ),
    "missing experiment config": (
        {"experiments": MACHINE_EXP.format(config="nope.yaml", tables="[3]", ctrls="[dfmrac]")},
        "nope.yaml: no such experiment config",
    ),
    "hold-out cell in training (new column)": (
        {
            "protocol": "machine",
            "experiments": MACHINE_EXP.format(
                config="sine_sweep", tables="[4]", ctrls="[pi_sfc, dfmrac]"
            ),
        },
        "table 4 dfmrac max_error_nm (row 0.05) is a hold-out cell of protocol 'machine'",
    ),
    "hold-out cell in training (appendix table)": (
        {
            "protocol": "machine",
            "experiments": MACHINE_EXP.format(
                config="table14_15_sine_amplitudes", tables="[14]", ctrls="[old_mrac_machine]"
            ),
        },
        "is a hold-out cell of protocol 'machine'",
    ),
    "simulation cell in a machine fit": (
        {"protocol": "machine"},
        "is not a training cell of protocol 'machine'",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_calibration_config(workdir, case):
    over, message = CASES[case]
    res = run_cli(workdir, calibration_yaml(**over))
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.splitlines() if x.strip()]
    assert len(lines) == 1, res.output
    assert message in lines[0], lines[0]
    assert "Traceback" not in res.output


def test_swept_key_cannot_be_free(workdir):
    exp = MACHINE_EXP.format(config="snr_dob_fig60", tables="[fig60]", ctrls="[dfmrac]")
    res = run_cli(workdir, calibration_yaml(
        experiments=exp, parameters=PARAM.format(key="dob.kind", bounds="[1, 2]", scale="linear"),
    ))  # fmt: skip
    assert res.exit_code == 2 and "sweeps 'dob.kind'" in res.output, res.output


def test_check_without_overlay(workdir):
    res = run_cli(workdir, calibration_yaml(), "--check")
    assert res.exit_code == 2 and "no committed overlay" in res.output, res.output


def test_real_subprocess_one_line_exit_2(workdir):
    """The installed entry point, in a fresh interpreter: a hold-out cell in training."""
    text = calibration_yaml(
        protocol="machine",
        experiments=MACHINE_EXP.format(config="sine_sweep", tables="[5]", ctrls="[new_mrac]"),
    )
    (workdir / "bad.yaml").write_text(text)
    root = Path(__file__).resolve().parents[3]
    env = {**os.environ, "PYTHONPATH": str(root)}
    proc = subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", "calibrate", str(workdir / "bad.yaml")],
        capture_output=True, text=True, env=env, cwd=workdir, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "is a hold-out cell" in proc.stderr
