"""Cross-validation by experiment on two cheap folds (Tables 3 and 13, 0.3 s each).

The published cells of both tables are replaced by the simulation at a known noise level,
so a fold fitted on the other table must predict its own at ratio ~1; the protocol must
keep every cell of the held-out fold out of that fold's objective.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from calibration_helpers import EXPERIMENT, calibration_yaml, simulated_published

from npmdm_cli.calibration import objective, session
from npmdm_cli.calibration.config import load_calibration
from npmdm_cli.calibration.folds import cv_scores
from npmdm_cli.config.errors import ConfigError

UN = EXPERIMENT.replace("name: tiny_noise", "name: tiny_un").replace('table: "3"', 'table: "13"')
UN = UN.replace("controllers: [old_mrac, new_mrac, dfmrac]", "controllers: [mrac_un, dfmrac_un]")
EXPERIMENTS = (
    "\n  - {config: tiny_noise.yaml, tables: [3], controllers: [old_mrac, new_mrac, dfmrac]}"
    "\n  - {config: tiny_un.yaml, tables: [13], controllers: [mrac_un, dfmrac_un]}"
)
CV = "{folds: {t3: [3], t13: [13]}, max_evaluations: 6, refit_all: false}"


def cv_yaml(**over: str) -> str:
    parts = {"experiments": EXPERIMENTS, "cross_validation": CV, "identifiability": None}
    return calibration_yaml(**{**parts, **over})


@pytest.fixture
def cvdir(tmp_path: Path) -> Path:
    (tmp_path / "tiny_noise.yaml").write_text(EXPERIMENT)
    (tmp_path / "tiny_un.yaml").write_text(UN)
    (tmp_path / "tiny.yaml").write_text(cv_yaml())
    return tmp_path


@pytest.fixture(scope="module")
def published_3_13(tmp_path_factory):
    """Tables 3 and 13 replaced by the tiny experiments simulated at TRUE_SIGMA."""
    d = tmp_path_factory.mktemp("target")
    return simulated_published(d, {"tiny_noise.yaml": EXPERIMENT, "tiny_un.yaml": UN}, cv_yaml())


def test_each_fold_is_fitted_without_it_and_predicts_it(cvdir, published_3_13, monkeypatch):
    seen: list[set] = []
    real = objective.Evaluator.residuals_of

    def spy(self, cells):
        seen.append(set(cells["table"]))
        return real(self, cells)

    monkeypatch.setattr(objective.Evaluator, "residuals_of", spy)
    doc = session.calibrate(
        cvdir / "tiny.yaml", results_root=cvdir / "results", published=published_3_13,
        echo=lambda s: None,
    )  # fmt: skip
    assert doc["status"] == "cross-validated"
    folds = doc["folds"]
    assert list(folds) == ["t3", "t13"]
    assert folds["t3"]["training"] == ["tiny_un.yaml"]
    assert folds["t13"]["training"] == ["tiny_noise.yaml"]
    # the objective saw Table 13 only, then Table 3 only
    assert {3} not in seen[: folds["t3"]["n_evaluations"]]
    assert all(t == {13} for t in seen[: folds["t3"]["n_evaluations"]])
    assert all(t == {3} for t in seen[folds["t3"]["n_evaluations"] :])
    for name, table in (("t3", 3), ("t13", 13)):
        cells = pd.DataFrame(folds[name]["cells"])
        assert set(cells["table"]) == {table} and set(cells["split"]) == {"holdout"}
        # fitted on the other table alone, the noise level predicts this one
        assert np.nanmax(np.abs(np.log10(cells["ratio"]))) < 0.05
    cv = doc["cross_validation"]
    assert cv["scored_folds"] == ["t13", "t3"]
    # Table 13's columns are MRAC-UN and DFMRAC-UN: adaptive; Table 3's old MRAC is not in
    # the baseline columns of the machine (pi_sfc, old_mrac_machine)
    assert cv["adaptive"]["n"] == 4 + 4
    # the claims judged out of fold: none reads Table 3 or 13, so none is scorable here
    claims = cv["claims"]
    assert (claims["n"], claims["scorable"], claims["not_cell_based"]) == (13, 0, 3)
    saved = json.loads((cvdir / "results" / "tiny" / "calibration.json").read_text())
    assert saved["cross_validation"] == json.loads(json.dumps(cv))
    assert (cvdir / "results" / "tiny" / "folds" / "t3.yaml").is_file()


def test_a_looked_at_fold_is_left_out_of_the_scores():
    pred = pd.DataFrame(
        {
            "fold": ["a", "a", "b", "b"],
            "table": [8, 8, 18, 18],
            "controller": ["dfmrac", "pi_sfc", "dfmrac", "pi_sfc"],
            "ratio": [10.0, 1.0, 1.2, 2.0],
        }
    )
    both = cv_scores(pred)
    assert both["adaptive"]["n"] == 2 and both["high_motion_adaptive"]["n"] == 2
    only_b = cv_scores(pred, looked_at=["a"])
    assert only_b["scored_folds"] == ["b"] and only_b["looked_at"] == ["a"]
    assert only_b["adaptive"]["n"] == 1
    assert only_b["adaptive"]["median_abs_log10"] == pytest.approx(np.log10(1.2))
    assert only_b["baseline"]["median_abs_log10"] == pytest.approx(np.log10(2.0))
    assert only_b["adaptive"]["within_x1_5"] == 1.0 and both["adaptive"]["within_x1_5"] == 0.5


@pytest.mark.parametrize(
    ("over", "message"),
    [
        ({"cross_validation": "{folds: {t3: [3]}}"}, "at least two folds"),
        ({"cross_validation": "{folds: {t3: [3], t13: []}}"}, "names no table"),
        ({"cross_validation": "{folds: {t3: [3], x: [3, 13]}}"}, "also in fold"),
        ({"cross_validation": "{folds: {t3: [3], t13: [13]}, looked_at: [t9]}"}, "not folds"),
        (
            {
                "experiments": "\n  - {config: tiny_noise.yaml, tables: [3], controllers: [old_mrac]}"
            },
            "nothing is left to fit",
        ),
        (
            {
                "parameters": "\n  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log,"
                " only: [tiny_un.yaml]}"
            },
            "nothing fits it",
        ),
    ],
)
def test_bad_cross_validation_is_one_line(cvdir, over, message):
    (cvdir / "tiny.yaml").write_text(cv_yaml(**over))
    with pytest.raises(ConfigError) as err:
        load_calibration(cvdir / "tiny.yaml")
    assert len(err.value.problems) == 1 and message in err.value.problems[0]


def test_a_fold_no_experiment_simulates_is_refused(cvdir, published_3_13):
    (cvdir / "tiny.yaml").write_text(
        cv_yaml(cross_validation="{folds: {t3: [3], t13: [13], t2: [2]}}")
    )
    with pytest.raises(ConfigError, match="no experiment simulates a cell of tables"):
        session.calibrate(
            cvdir / "tiny.yaml", results_root=cvdir / "results", published=published_3_13,
            echo=lambda s: None, folds=["t2"],
        )  # fmt: skip


def test_cli_unknown_fold_and_fold_without_cv_exit_2(cvdir):
    cmd = [sys.executable, "-m", "npmdm_cli.cli", "calibrate", str(cvdir / "tiny.yaml")]
    r = subprocess.run([*cmd, "--fold", "t9"], capture_output=True, text=True, cwd=cvdir)
    assert r.returncode == 2 and "not a fold" in r.stderr and "Traceback" not in r.stderr
    (cvdir / "plain.yaml").write_text(calibration_yaml())
    cmd[-1] = str(cvdir / "plain.yaml")
    r = subprocess.run([*cmd, "--fold", "t3"], capture_output=True, text=True, cwd=cvdir)
    assert r.returncode == 2 and "no cross_validation" in r.stderr


def test_ctrl_c_keeps_every_finished_fold_and_the_best_of_the_current(
    cvdir, published_3_13, monkeypatch
):
    real = objective.Evaluator.simulate_many
    calls = {"n": 0}

    def interrupting(self, plans, points):
        calls["n"] += 1
        if self.protocol.holdout_tables == (13,) and self.n_evals >= 2:
            raise KeyboardInterrupt
        return real(self, plans, points)

    monkeypatch.setattr(objective.Evaluator, "simulate_many", interrupting)
    with pytest.raises(session.CalibrationInterrupted) as err:
        session.calibrate(
            cvdir / "tiny.yaml", results_root=cvdir / "results", published=published_3_13,
            echo=lambda s: None,
        )  # fmt: skip
    saved = json.loads(err.value.json_path.read_text())
    assert saved["folds"]["t3"]["status"] == "finished" and saved["folds"]["t3"]["cells"]
    current = saved["folds"]["t13"]
    assert current["status"] == "interrupted" and current["n_evaluations"] == 2
    assert set(current["parameters"]) == {"sensor.noise_std_m"}
    assert (cvdir / "results" / "tiny" / "folds" / "t3.yaml").is_file()  # written as it ended


def _doc(name, looked, ratios):
    """A calibration.json with two finished folds of DFMRAC and PI-SFC cells at ``ratios``."""
    folds = {}
    for fold, table in (("a", 8), ("b", 18)):
        cells = [
            {"table": table, "row": "1", "controller": c, "metric": "rmse_nm",
             "published": 10.0, "simulated": 10.0 * ratios[(fold, c)],
             "ratio": ratios[(fold, c)], "split": "holdout"}
            for c in ("dfmrac", "pi_sfc")
        ]  # fmt: skip
        folds[fold] = {"status": "finished", "parameters": {"x": 1.0}, "cells": cells}
    return {"name": name, "folds": folds, "cross_validation": {"looked_at": looked}}


def test_compare_scores_on_common_folds_and_bands_the_members():
    from npmdm_cli.calibration.folds import compare

    good = _doc(
        "good",
        [],
        {("a", "dfmrac"): 0.5, ("a", "pi_sfc"): 1.0, ("b", "dfmrac"): 0.8, ("b", "pi_sfc"): 1.1},
    )
    near = _doc(
        "near",
        [],
        {("a", "dfmrac"): 2.0, ("a", "pi_sfc"): 1.0, ("b", "dfmrac"): 1.3, ("b", "pi_sfc"): 0.9},
    )
    far = _doc(
        "far",
        ["a"],
        {("a", "dfmrac"): 1.0, ("a", "pi_sfc"): 1.0, ("b", "dfmrac"): 10.0, ("b", "pi_sfc"): 1.0},
    )
    res = compare({"good": good, "near": near, "far": far}, tolerance=0.05)
    assert res["common_folds"] == ["b"]  # far looked at fold a: nobody is scored there
    assert res["structures"]["far"]["scores"]["scored_folds"] == ["b"]
    assert res["members"] == ["good", "near"]  # |log10 0.8| = 0.097, |log10 1.3| = 0.114
    band = res["band"]
    # fold b: DFMRAC 8..13 covers 10, PI-SFC 9..11 covers 10
    assert band["overall"]["inside"] == 2 and band["overall"]["n"] == 2
    assert band["high-motion adaptive"]["median_width"] == pytest.approx(1.3 / 0.8)
    tight = compare({"good": good, "near": near}, tolerance=0.005)  # medians 0.199, 0.207
    # one member: a zero-width band holds only the cell it predicts exactly (PI-SFC, fold a)
    assert tight["members"] == ["good"] and tight["band"]["overall"]["inside"] == 1


def test_crossval_cli_prints_the_table_and_refuses_a_plain_calibration(tmp_path):
    ratios = {
        ("a", "dfmrac"): 0.5,
        ("a", "pi_sfc"): 1.0,
        ("b", "dfmrac"): 0.8,
        ("b", "pi_sfc"): 1.1,
    }
    (tmp_path / "one.json").write_text(json.dumps(_doc("one", [], ratios)))
    cmd = [sys.executable, "-m", "npmdm_cli.cli", "crossval", str(tmp_path / "one.json")]
    r = subprocess.run([*cmd, "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "common folds" in r.stdout and "one" in r.stdout
    assert "conformal band at 80 %" in r.stdout
    assert (tmp_path / "o" / "crossval.json").is_file() and (tmp_path / "o" / "band.csv").is_file()
    (tmp_path / "plain.json").write_text(json.dumps({"name": "plain", "parameters": {}}))
    r = subprocess.run([*cmd[:-1], str(tmp_path / "plain.json")], capture_output=True, text=True)
    assert r.returncode == 2 and "no cross-validation folds" in r.stderr
    assert "Traceback" not in r.stderr


def test_a_fold_whose_every_point_fails_is_refused_and_no_overlay(cvdir, published_3_13):
    """0.1 mm of noise past a position bound just above the reference: every run diverges."""
    params = "\n  plant.position_bound_m: {bounds: [1.1e-7, 1.2e-7], scale: log}"
    text = cv_yaml(parameters=params) + "fixed:\n  sensor.noise_std_m: 1.0e-4\n"
    (cvdir / "tiny.yaml").write_text(text.replace("max_evaluations: 6", "max_evaluations: 2"))
    with pytest.raises(session.CalibrationFailed, match="fold t3: every one of the 2") as exc:
        session.calibrate(
            cvdir / "tiny.yaml", results_root=cvdir / "results", published=published_3_13,
            echo=lambda s: None,
        )  # fmt: skip
    assert "diverged" in str(exc.value)
    doc = json.loads((cvdir / "results" / "tiny" / "calibration.json").read_text())
    assert doc["folds"]["t3"]["status"] == "failed"
    assert not list((cvdir / "results").rglob("*.yaml"))
