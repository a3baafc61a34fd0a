"""The tuning objective: log errors, the per-model score, the robust aggregate, penalties,
and a residual vector whose squared norm is the objective (both optimisers agree)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.tuning import objective as O
from npmdm_cli.tuning.config import ObjectiveConfig

OBJ = ObjectiveConfig()


def test_log_errors_and_the_failed_penalty():
    lr, lm = O.log_errors(np.array([10.0, 1.0, 5.0]), np.array([100.0, 10.0, np.nan]),
                          np.array([True, False, True]), OBJ)  # fmt: skip
    assert lr.tolist() == pytest.approx([1.0, OBJ.failed_penalty_log10, math.log10(5.0)])
    assert lm.tolist() == pytest.approx([2.0, OBJ.failed_penalty_log10, OBJ.failed_penalty_log10])


def test_model_score_is_the_weighted_mean_of_the_rows_mean():
    obj = ObjectiveConfig(rmse_weight=1.0, max_error_weight=3.0)
    a = O.Term(np.array([1.0, 3.0]), np.array([2.0, 2.0]), weight=1.0)  # rows mean 1*2+3*2 = 8
    b = O.Term(np.array([0.0]), np.array([1.0]), weight=3.0)  # 0 + 3 = 3
    # (1 * 8 + 3 * 3) / ((1 + 3) * (1 + 3)) = 17 / 16
    assert O.model_score([a, b], obj) == pytest.approx(17.0 / 16.0)


@pytest.mark.parametrize("how", ["mean", "worst", "quantile"])
def test_the_residuals_square_to_the_objective(how):
    obj = ObjectiveConfig(rmse_weight=1.0, max_error_weight=0.5, aggregate=how, q=0.5)
    rng = np.random.default_rng(3)
    per_model = {
        m: ([O.Term(rng.uniform(0, 2, n), rng.uniform(0.5, 3, n), w)
             for n, w in ((2, 1.0), (3, 2.0))], pen)
        for m, pen in (("nominal", 0.0), ("machine", 0.7), ("h3", 0.0))
    }  # fmt: skip
    j, res, scores = O.combine(per_model, {"gain_margin": 0.4, "weight_growth": 0.0}, obj)
    assert res @ res == pytest.approx(j + O.FLOOR_LOG10)
    assert scores["machine"] == pytest.approx(O.model_score(per_model["machine"][0], obj) + 0.7)
    assert j == pytest.approx(O.aggregate(np.array(list(scores.values())), how, 0.5) + 0.4)


def test_aggregate_mean_worst_quantile():
    s = np.array([1.0, 4.0, 2.0, 3.0])
    assert O.aggregate(s, "mean") == pytest.approx(2.5)
    assert O.aggregate(s, "worst") == 4.0
    assert O.aggregate(s, "quantile", 0.5) == 2.0  # nearest rank: the 2nd of 4
    assert O.aggregate(s, "quantile", 0.75) == 3.0
    assert O.aggregate(s, "quantile", 0.9) == 4.0
    assert O.pick(s, "worst").tolist() == [0, 1, 0, 0]


def test_penalty_grows_with_the_excess():
    assert O.penalty(0.01, 0.02, OBJ) == 0.0
    assert O.penalty(0.03, 0.02, OBJ) == pytest.approx(OBJ.constraint_penalty_log10 * 1.5)
    assert O.penalty(3.0, 6.0, OBJ, upper=False) == pytest.approx(1.5)  # a margin 50 % short
    assert O.penalty(math.nan, 1.0, OBJ) > O.penalty(1e9, 1.0, OBJ) - 1e-9
