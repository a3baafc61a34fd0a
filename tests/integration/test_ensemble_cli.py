"""``--model ENSEMBLE`` through real subprocesses: every member runs, the band is written.

A tiny ensemble of two overlays that differ in the sensor noise only (so the band is wide
and its order is known: the quiet member is low on every noise-driven cell), on a
one-config catalogue with Table 3's set-up, shortened.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import run_cli, run_reproduce, tiny_model_catalogue


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tiny_model_catalogue(tmp_path_factory.mktemp("ensemble"), "loud.yaml")


def _one_line_exit_2(proc) -> str:
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    return lines[0]


@pytest.fixture(scope="module")
def reproduced(work):
    proc = run_reproduce(
        "--configs", "configs", "--only", "3", "--results", "results",
        "--model", "duo", cwd=work,
    )  # fmt: skip
    return proc


def test_reproduce_runs_each_member_in_its_own_folder(work, reproduced):
    models = work / "results" / "models"
    for member in ("quiet", "loud"):
        runs = pd.read_csv(models / member / "table03_noise_sim" / "runs.csv")
        assert set(runs["model"]) == {member}
    assert "ensemble duo (configs/machine/duo.yaml): members quiet, loud" in reproduced.stdout


def test_reproduce_writes_the_band_and_its_coverage(work, reproduced):
    d = work / "results" / "models"
    band = pd.read_csv(d / "duo" / "band.csv")
    # Table 3 has three controllers; new_mrac is not run: its 2 cells have no band
    assert len(band) == 6
    ran = band[band["controller"] != "new_mrac"]
    assert band.loc[band["controller"] == "new_mrac", ["low", "high"]].isna().all().all()
    assert (ran["low"] == ran["simulated_quiet"]).all()  # the noise sets these cells
    assert (ran["high"] == ran["simulated_loud"]).all()
    geo = np.sqrt(ran["simulated_quiet"] * ran["simulated_loud"])
    np.testing.assert_allclose(ran["central"], geo, rtol=1e-5)
    within = (ran["low"] <= ran["published"]) & (ran["published"] <= ran["high"])
    doc = json.loads((d / "duo" / "bands.json").read_text())
    overall = doc["groups"]["overall"]
    assert (overall["n"], overall["inside"], overall["no_band"]) == (6, int(within.sum()), 2)
    assert overall["median_width"] == pytest.approx(np.median(ran["high"] / ran["low"]), rel=1e-5)
    assert doc["ensemble"]["rule"] == "a test pair" and doc["members"] == ["quiet", "loud"]
    line = next(x for x in reproduced.stdout.splitlines() if x.strip().startswith("overall"))
    assert f"{int(within.sum())}/6" in line and "(2 without band)" in line
    # the wide form: each member, then the central value with its band
    wide = pd.read_csv(d / "side_by_side.csv")
    assert {"simulated_quiet", "simulated_loud", "simulated_duo", "low_duo", "high_duo"} <= set(
        wide.columns
    )
    np.testing.assert_allclose(
        wide["ratio_duo"], wide["simulated_duo"] / wide["published"], rtol=1e-5
    )
    # the report: the coverage table, the figure with its band
    report = (work / "results" / "report.md").read_text()
    assert (
        "Prediction bands: coverage" in report and "`duo` is an ensemble of quiet, loud" in report
    )
    assert (d / "plots" / "table03_noise_sim.png").stat().st_size


def test_run_with_an_ensemble_runs_every_member_then_the_band(work):
    proc = run_cli(
        "run", "configs/table03_noise_sim.yaml", "--model", "duo", "--set", "duration_s=0.02",
        cwd=work,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    results = work / "results"
    for member in ("quiet", "loud"):
        runs = pd.read_csv(results / f"table03_noise_sim@{member}" / "runs.csv")
        assert set(runs["model"]) == {member}
    band = pd.read_csv(results / "table03_noise_sim@duo" / "band.csv")
    assert len(band) == 6 and (band["low"] <= band["high"]).sum() == 4
    assert (results / "table03_noise_sim@duo" / "bands.json").is_file()


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: bad\nstatus: ensemble\nmembers: [quiet]\nrule: r\n", "members"),
        ("name: bad\nstatus: ensemble\nmembers: [quiet, duo]\nrule: r\n", "is an ensemble"),
        ("name: bad\nstatus: ensemble\nmembers: [quiet, lod]\nrule: r\n", "did you mean 'loud'"),
    ],
    ids=["one member", "nested", "unknown member"],
)
def test_a_bad_ensemble_is_one_line_exit_2_before_any_run(work, text, message):
    (work / "configs" / "machine" / "bad.yaml").write_text(text)
    try:
        for args in (
            ["run", "configs/table03_noise_sim.yaml", "--model", "bad"],
            [
                "reproduce",
                "--configs",
                "configs",
                "--only",
                "3",
                "--results",
                "r2",
                "--model",
                "bad",
            ],
        ):
            line = _one_line_exit_2(run_cli(*args, cwd=work))
            assert "bad.yaml" in line and message in line, line
        assert not (work / "r2").exists()
    finally:
        (work / "configs" / "machine" / "bad.yaml").unlink()


BANDED = """name: banded
plant: {sensor.noise_std_m: 1.0e-9}
fitted_on:
  training: ['table03_noise_sim: Tables 3 (dfmrac)']
scores:
  cross_validated:
    scored_folds: [t67]
    looked_at: [t89]
    adaptive: {n: 4, median_factor: 1.19}
    band:
      kind: conformal
      level: 0.8
      halfwidth_log10: {adaptive: 0.3, baseline: null}
      out_of_fold_coverage:
        overall: {n: 4, inside: 3, coverage: 0.75, no_band: 0, median_width: 4.0}
      scored_folds: [t67]
"""


def test_a_cross_validated_model_carries_its_conformal_band(work):
    """A single overlay with a cross-validation band: ``reproduce --model`` gives every
    cell of a banded column group ``simulated ×/÷ 10**q``, writes it beside the runs and
    says which coverage predicts (out of fold) and which is in-sample."""
    (work / "configs" / "machine" / "banded.yaml").write_text(BANDED)
    proc = run_reproduce(
        "--configs", "configs", "--only", "3", "--results", "results_banded",
        "--model", "banded", cwd=work,
    )  # fmt: skip
    assert "conformal band at 80 %, q pooled" in proc.stdout
    assert "out of fold, measured on the leave-one-fold-out bands" in proc.stdout
    assert "3/4 = 75 % inside" in proc.stdout
    d = work / "results_banded" / "models"
    band = pd.read_csv(d / "banded" / "band.csv")
    ad = band[band["controller"] == "dfmrac"]
    assert len(ad) == 2
    np.testing.assert_allclose(ad["low"], ad["simulated"] / 10**0.3, rtol=1e-5)
    np.testing.assert_allclose(ad["high"], ad["simulated"] * 10**0.3, rtol=1e-5)
    # old MRAC is in neither group (baseline: PI-SFC, old MRAC of the machine): no band
    assert band.loc[band["controller"] != "dfmrac", ["low", "high"]].isna().all().all()
    doc = json.loads((d / "banded" / "bands.json").read_text())
    assert doc["kind"] == "conformal" and doc["groups_are"].startswith("in-sample")
    assert doc["out_of_fold"]["overall"]["inside"] == 3
    wide = pd.read_csv(d / "side_by_side.csv")
    assert {"low_banded", "high_banded"} <= set(wide.columns)
    report = (work / "results_banded" / "report.md").read_text()
    assert "carries a conformal band at 80 %" in report and "in-sample" in report
    assert "**Fit, not prediction.** `banded` was fitted on `table03_noise_sim" in report
    assert (
        "adaptive ×1.19, high-motion adaptive not scored" in report and "not scored: t89" in report
    )


def test_run_with_a_cross_validated_model_writes_its_band(work):
    (work / "configs" / "machine" / "banded.yaml").write_text(BANDED)
    proc = run_cli(
        "run", "configs/table03_noise_sim.yaml", "--model", "banded", "--out", "run_banded",
        cwd=work,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "conformal band at 80 % (in-sample coverage):" in proc.stdout
    band = pd.read_csv(work / "run_banded" / "band.csv")
    ad = band[band["controller"] == "dfmrac"]
    np.testing.assert_allclose(ad["high"] / ad["low"], 10**0.6, rtol=1e-5)
