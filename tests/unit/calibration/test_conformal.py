"""Conformal prediction bands from cross-validation: the half-width and the fold rule.

A cell's band is ``simulated ×/÷ 10**q`` with ``q`` calibrated on the *other* folds'
out-of-fold errors (split conformal, Lei et al. 2018); these tests pin the order statistic
and that no fold calibrates its own band.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from npmdm_cli.calibration.folds import conformal_band
from npmdm_cli.published.bands import conformal_halfwidth


def test_halfwidth_is_the_ceil_n_plus_1_level_order_statistic():
    scores = np.arange(1, 10) / 10.0  # 0.1 .. 0.9, n = 9
    assert conformal_halfwidth(scores, 0.8) == pytest.approx(0.8)  # ceil(10 * 0.8) = 8th
    assert conformal_halfwidth(scores, 0.5) == pytest.approx(0.5)  # ceil(5) = 5th
    assert conformal_halfwidth(scores[::-1], 0.9) == pytest.approx(0.9)  # order-free
    assert conformal_halfwidth(scores[:3], 0.8) == np.inf  # ceil(3.2) = 4 > 3: no finite band
    assert np.isnan(conformal_halfwidth(np.array([np.nan]), 0.8))
    assert conformal_halfwidth(np.array([0.2, np.nan, 0.1, 0.3, 0.4]), 0.5) == pytest.approx(0.3)


def _cells(errors: dict[tuple[str, str], list[float]]) -> pd.DataFrame:
    """Predicted cells: per (fold, controller) the given log10 ratios, published 10 nm."""
    rows = []
    for (fold, ctrl), logs in errors.items():
        for i, e in enumerate(logs):
            rows.append(
                {"fold": fold, "table": 6, "row": str(i), "controller": ctrl,
                 "metric": "rmse_nm", "published": 10.0, "simulated": 10.0 * 10**e,
                 "ratio": 10**e}
            )  # fmt: skip
    return pd.DataFrame(rows)


def test_each_fold_is_banded_by_the_other_folds_errors():
    # fold a misses by 10**0.1, fold b by 10**0.5 (adaptive); baseline exact in both
    cells = _cells(
        {
            ("a", "dfmrac"): [0.1] * 9,
            ("b", "dfmrac"): [-0.5] * 9,
            ("a", "pi_sfc"): [0.0] * 9,
            ("b", "pi_sfc"): [0.0] * 9,
        }
    )
    out, overall = conformal_band(cells, ["a", "b"], 0.8)
    q = out.set_index(["fold", "controller"])["halfwidth_log10"].groupby(level=[0, 1]).first()
    assert q["a", "dfmrac"] == pytest.approx(0.5)  # calibrated on fold b, not on its own 0.1
    assert q["b", "dfmrac"] == pytest.approx(0.1)
    assert q["a", "pi_sfc"] == pytest.approx(0.0)
    inside = (out["low"] <= out["published"]) & (out["published"] <= out["high"] * (1 + 1e-12))
    assert inside[out["fold"] == "a"].all()  # 0.1 <= 0.5
    assert not inside[(out["fold"] == "b") & (out["controller"] == "dfmrac")].any()
    assert overall["adaptive"] == pytest.approx(0.5)  # all 18 adaptive cells: 15th of 18
    assert overall["baseline"] == pytest.approx(0.0)
    # a fold outside `scored` (looked at) neither gets a band nor calibrates one
    out2, _ = conformal_band(cells, ["a"], 0.8)
    assert set(out2["fold"]) == {"a"} and np.isnan(out2["halfwidth_log10"]).all()  # no band


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-1.5, 1.5), min_size=30, max_size=60),
    st.floats(0.5, 0.85),
    st.floats(0.0, 0.1),
)
def test_band_is_symmetric_in_log_and_grows_with_the_level(logs, level, extra):
    n = len(logs) // 3
    cells = _cells({(f, "dfmrac"): logs[i * n : (i + 1) * n] for i, f in enumerate("abc")})
    lo, _ = conformal_band(cells, list("abc"), level)
    hi, _ = conformal_band(cells, list("abc"), min(level + extra, 0.95))
    assert np.allclose(lo["low"] * lo["high"], lo["simulated"] ** 2, rtol=1e-9)
    assert (hi["halfwidth_log10"].to_numpy() >= lo["halfwidth_log10"].to_numpy()).all()


def _two_folds() -> pd.DataFrame:
    # fold a misses by 10**0.1 (adaptive) and 10**0.2 (baseline), fold b by 10**0.5 and 0
    return _cells(
        {
            ("a", "dfmrac"): [0.1] * 9,
            ("b", "dfmrac"): [-0.5] * 9,
            ("a", "pi_sfc"): [0.2] * 9,
            ("b", "pi_sfc"): [0.0] * 9,
        }
    )


def test_each_fold_reports_the_half_width_it_got_and_its_coverage():
    """The band a model carries is pooled over the folds (adaptive 10**0.5 here); what was
    scored out of fold is each fold's band from the other folds' cells: fold a got 0.5
    (covered 9/9), fold b got 0.1 (covered 0/9); their coverage is not the pooled q's."""
    from npmdm_cli.calibration.folds import band_record, fold_bands

    cells, pooled = conformal_band(_two_folds(), ["a", "b"], 0.8)
    per = fold_bands(cells)
    assert per["a"]["adaptive"] == {"halfwidth_log10": pytest.approx(0.5), "n": 9, "inside": 9}
    assert per["b"]["adaptive"] == {"halfwidth_log10": pytest.approx(0.1), "n": 9, "inside": 0}
    assert per["a"]["baseline"]["halfwidth_log10"] == pytest.approx(0.0)
    assert per["a"]["baseline"]["inside"] == 0 and per["b"]["baseline"]["inside"] == 9
    assert pooled["adaptive"] == pytest.approx(0.5)
    rec = band_record(_two_folds(), ["a", "b"])
    assert rec["per_fold"] == per
    assert rec["out_of_fold_coverage"]["adaptive"]["inside"] == 9  # 9 + 0 of 18


def test_band_lines_label_the_pooled_q_and_give_each_fold_its_own():
    from npmdm_cli.calibration.crossval import score_lines
    from npmdm_cli.calibration.folds import band_record, compare, conformal_lines
    from npmdm_cli.published.bands import POOLED, band_lines

    rec = band_record(_two_folds(), ["a", "b"])
    lines = band_lines(rec)
    assert lines[0] == (
        f"conformal band at 80 %, q {POOLED} over a, b: adaptive x/÷3.16, baseline x/÷1.58"
    )
    assert "not itself scored out of fold" in POOLED
    assert lines[1].startswith(
        "out of fold, measured on the leave-one-fold-out bands (each fold's q from the other "
        "folds' cells): 18/36 = 50 % inside"
    )
    assert "(adaptive 9/18, baseline 9/18)" in lines[1]
    assert lines[2:] == [
        "  a: adaptive x/÷3.16 9/9, baseline x/÷1.00 0/9",
        "  b: adaptive x/÷1.26 0/9, baseline x/÷1.58 9/9",
    ]
    old = {k: v for k, v in rec.items() if k != "per_fold"}  # a record written before
    assert band_lines(old)[2:] == ["  per fold: not in this record"]
    scores = {"scored_folds": ["a", "b"], "looked_at": [], "band": rec}
    scores |= {k: {"n": 0} for k in ("adaptive", "high_motion_adaptive", "baseline")}
    assert [f"  {x}" for x in lines] == score_lines(scores)[-len(lines) :]
    doc = {"folds": {f: {"status": "finished", "cells": g.drop(columns="fold").to_dict("records")}
                     for f, g in _two_folds().groupby("fold")}}  # fmt: skip
    table = conformal_lines(compare({"s": doc}), 0.8)
    assert "q pooled" in table[1] and POOLED in table[0]
    assert table[-2:] == ["    " + x.strip() for x in lines[2:]]


def test_the_shipped_band_is_the_one_its_cross_validation_record_gives():
    """machine_cv_h3's overlay carries the band computed from its committed cross-validation
    (research/calibrations/cv/machine_cv_h3): pooled q, coverage and per fold, not pasted."""
    import json
    from pathlib import Path

    import yaml

    from npmdm_cli.calibration.crossval import predicted_cells
    from npmdm_cli.calibration.folds import band_record

    root = Path(__file__).resolve().parents[3]
    doc = json.loads((root / "research/calibrations/cv/machine_cv_h3/calibration.json").read_text())
    ov = yaml.safe_load((root / "configs/machine/machine_cv_h3.yaml").read_text())
    shipped = ov["scores"]["cross_validated"]["band"]
    rec = band_record(predicted_cells(doc["folds"]), shipped["scored_folds"], shipped["level"])
    assert shipped == {**rec, "halfwidth_log10": shipped["halfwidth_log10"]}
    assert shipped["halfwidth_log10"] == pytest.approx(rec["halfwidth_log10"])
    t67, t1617 = shipped["per_fold"]["t67"]["adaptive"], shipped["per_fold"]["t1617"]["adaptive"]
    assert (t67["inside"], t67["n"], t1617["inside"], t1617["n"]) == (64, 64, 3, 12)
