"""The per-table verdicts: fractions within a factor, the bars, the overview."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from npmdm_cli.published import verdicts as V


def test_median_one_with_few_cells_inside_reads_not_reproduced():
    # 40 % at x0.1, 20 % at x1.0, 40 % at x10: the median is exactly 1.0, 20 % within x1.5
    r = np.array([0.1] * 4 + [1.0] * 2 + [10.0] * 4)
    out = V.judge(r)
    assert out["median_ratio"] == pytest.approx(1.0)
    assert out["within_x1.5"] == pytest.approx(0.2)
    assert out["verdict"] == V.NOT_REPRODUCED
    assert "x2" in out["bar"]


def test_bars_at_their_edges():
    inside, outside = 1.49, 1.51
    # 8 of 10 within x1.5: reproduced
    assert V.judge(np.array([inside] * 8 + [5.0] * 2))["verdict"] == V.REPRODUCED
    # 7 of 10 within x1.5 but 5 of 10 within x2: partly
    r = np.array([inside] * 5 + [outside] * 2 + [5.0] * 3)
    assert V.judge(r)["verdict"] == V.PARTLY
    # 4 of 10 within x2: not reproduced
    assert V.judge(np.array([1.0] * 4 + [2.1] * 6))["verdict"] == V.NOT_REPRODUCED
    # the band is symmetric on a log scale
    assert V.within(np.array([1 / 1.5, 1.5, 1 / 1.51, 1.51]), 1.5).tolist() == [
        True,
        True,
        False,
        False,
    ]


def test_no_finite_cell_is_not_run():
    out = V.judge(np.array([np.nan, np.inf]))
    assert out["verdict"] == V.NOT_RUN and out["cells"] == 0


@given(st.lists(st.floats(1e-3, 1e3), min_size=1, max_size=40))
def test_fractions_are_monotone_in_the_factor(values):
    out = V.judge(np.array(values))
    fr = [out[f"within_x{f:g}"] for f in V.FACTORS]
    assert fr == sorted(fr)
    # the verdict agrees with the counted fraction within x1.5 (an independent count)
    logs = np.abs(np.log10(np.array(values)))
    frac = float(np.mean(logs <= np.log10(1.5) + 1e-12))
    assert (out["verdict"] == V.REPRODUCED) == (frac >= 0.8)


def test_table_verdicts_and_summary_line_show_fractions_beside_the_median():
    frame = pd.DataFrame(
        {
            "table": [4] * 5 + [5] * 5,
            "metric": ["max_error_nm"] * 5 + ["rmse_nm"] * 5,
            "ratio": [1.0, 1.1, 0.9, 1.2, 1.3] + [0.1, 0.2, 1.0, 5.0, 9.0],
        }
    )
    t = V.table_verdicts(frame)
    assert t["verdict"].tolist() == [V.REPRODUCED, V.NOT_REPRODUCED]
    line = V.summary_line(t.iloc[0])
    assert "median x1.1" in line and "80/100/100 %" in line and "reproduced" in line
    assert ">= 80 % of cells within x1.5" in line


def test_table_level_takes_the_weakest_metric_and_overview_sorts_tables():
    verdicts = pd.DataFrame(
        {
            "table": [2, 2, 4, 8],
            "verdict": [V.REPRODUCED, V.PARTLY, V.REPRODUCED, V.NOT_REPRODUCED],
        }
    )
    level = V.table_level(verdicts)
    assert level == {2: V.PARTLY, 4: V.REPRODUCED, 8: V.NOT_REPRODUCED}
    ov = V.overview(level, {2: V.REPRODUCED, 4: V.NOT_REPRODUCED, 8: V.NOT_REPRODUCED})
    assert ov == {"nominal": [4], "model": [2], "partly": [], "neither": [8]}


def test_a_verdict_cell_shows_the_shares_its_bars_count():
    from npmdm_cli.published.verdicts import judge, verdict_cell

    assert verdict_cell(judge([1.0] * 9 + [3.0])) == "**reproduced** (90 % within ×1.5, median ×1)"
    assert verdict_cell(judge([1.0] * 6 + [1.8] * 4)) == (
        "partly (60 % within ×1.5, 100 % within ×2, median ×1)"
    )
    assert verdict_cell(judge([10.0] * 9 + [1.0])) == "not reproduced (10 % within ×2, median ×10)"
    assert verdict_cell(judge([])) == "not run"
