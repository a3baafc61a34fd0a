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
