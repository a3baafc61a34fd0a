"""Reproduction checks of the simulation chapter (Chapter 4) against the published values.

These run the shipped configs (short: 4 s of simulated time each) and fail when the
reproduction drifts. Tolerances are stated per check; the published values come from
``npmdm_cli/data/published.csv`` (transcribed from the thesis).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.compare import compare
from npmdm_cli.study.matrix import expand
from npmdm_cli.study.records import build_frame
from npmdm_cli.study.rows import execute

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def run_config(name: str, trace_dir: Path | None = None) -> pd.DataFrame:
    raw, lines = load_yaml(CONFIGS / f"{name}.yaml")
    runs = expand(raw, name, lines, experiment=name)
    rows = {r.key: execute(r, trace_dir) for r in runs}
    return build_frame(runs, rows)


@pytest.fixture(scope="module")
def table02_traces(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("table02") / "traces"


@pytest.fixture(scope="module")
def table02(table02_traces) -> pd.DataFrame:
    return run_config("table02_sine_sim", table02_traces)


def test_table02_within_factor_1_5(table02):
    """Issue bar: every simulated Table 2 value within a factor 1.5 of the published one."""
    cmp = compare(table02, [2], [])
    assert len(cmp) == 6 and cmp["simulated"].notna().all()
    assert ((cmp["ratio"] >= 1 / 1.5) & (cmp["ratio"] <= 1.5)).all(), cmp.to_string()


def test_table02_weights_have_the_published_magnitudes(table02):
    """Section 4.1 (Figures 11-12): old MRAC W1, W2 ~ 1e-17-1e-15 and W3 ~ 1e-7; new MRAC
    W3 ~ 1e-5 with the other weights orders of magnitude smaller. Checked to a decade."""
    w = {r.controller: np.array(json.loads(r.w_final)) for r in table02.itertuples()}
    old, new = np.abs(w["old_mrac"]), np.abs(w["new_mrac"])
    assert old[:2].max() < 1e-14 and 1e-8 < old[2] < 1e-6
    assert 1e-6 < new[2] < 1e-4
    assert np.delete(new, 2).max() < 1e-3 * new[2]


@pytest.mark.parametrize(
    "preset,gamma", [("old_mrac", (10.0, 10.0, 2e4)), ("new_mrac", (10.0, 10.0, 1e6, 1e2, 1e2))]
)
def test_table02_weights_have_the_direction_of_eq62(table02, table02_traces, preset, gamma):
    """The published magnitudes with their direction: from W(0) = 0 the integral law (Eq. 62)
    gives ``W(T) = Gamma Ts sum_k phi_k s_k``, computed here from the run's own traces (kept
    every 10th sample, so the sum is scaled by 10). Measured: within 1-5 % for the three
    weights that are not at the rounding floor, sign included; a flipped law gives -1."""
    row = table02[table02["preset"] == preset].iloc[0]
    d = np.load(table02_traces / f"{row['run_key']}.npz")
    every = round(float(d["t"][1] - d["t"][0]) / 1e-4)
    expected = np.array(gamma) * 1e-4 * every * (d["phi"] * d["s"][:, None]).sum(axis=0)
    final = np.array(json.loads(row["w_final"]))
    big = np.abs(expected) > 1e-3 * np.abs(expected).max()
    assert big.sum() >= 1
    np.testing.assert_array_less(0.85, final[big] / expected[big])
    np.testing.assert_array_less(final[big] / expected[big], 1.15)


@pytest.mark.parametrize(
    "name,table", [("table03_noise_sim", 3), ("table13_unknown_input_sim", 13)]
)
def test_noise_tables_documented_mismatch(name, table):
    """Tables 3 and 13 are not reproduced with the stated sigma = 1 nm: white noise of 1 nm
    gives RMSE ~1.02 nm (ratio 0.31) and max 4.2-5.3 nm (ratio 0.29-0.44, the maximum of
    40 000 Gaussian samples varies by ~20 % between noise seeds) where the thesis reports ~3.3
    and ~12.5 nm (README, "Reproducing the thesis"). This pins the documented ratios so that
    a change of the noise model is noticed: RMSE 0.28-0.34, max 0.25-0.50."""
    cmp = compare(run_config(name), [table], [])
    assert cmp["simulated"].notna().all()
    rmse = cmp[cmp["metric"] == "rmse_nm"]["ratio"]
    peak = cmp[cmp["metric"] == "max_error_nm"]["ratio"]
    assert ((rmse > 0.28) & (rmse < 0.34)).all(), cmp.to_string()
    assert ((peak > 0.25) & (peak < 0.50)).all(), cmp.to_string()
