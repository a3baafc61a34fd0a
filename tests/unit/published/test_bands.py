"""The band arithmetic of an ensemble: low, central, high per cell; coverage and width."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from npmdm_cli.published.bands import band, band_frame, coverage, coverage_title, inside

positive = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)
matrices = st.integers(1, 12).flatmap(
    lambda n: st.integers(2, 5).flatmap(
        lambda k: st.lists(st.lists(positive, min_size=k, max_size=k), min_size=n, max_size=n)
    )
)


@settings(max_examples=200, deadline=None)
@given(matrices)
def test_low_central_high_are_min_geometric_mean_max(rows):
    v = np.array(rows)
    low, central, high = band(v)
    assert (low <= central).all() and (central <= high).all()
    for i, r in enumerate(rows):
        assert low[i] == min(r) and high[i] == max(r)
        geo = math.exp(sum(math.log(x) for x in r) / len(r))
        assert central[i] == pytest.approx(geo, rel=1e-12)


def test_a_member_without_value_leaves_no_band_and_zero_no_central():
    low, central, high = band(np.array([[1.0, np.nan], [0.0, 2.0]]))
    assert np.isnan([low[0], central[0], high[0]]).all()
    assert (low[1], high[1]) == (0.0, 2.0) and np.isnan(central[1])


def test_inside_includes_both_ends_and_not_beyond():
    low, high = np.array([1.0] * 5), np.array([4.0] * 5)
    published = np.array([1.0, 2.0, 4.0, 0.999, 4.001])
    assert inside(low, published, high).tolist() == [True, True, True, False, False]
    assert not inside([np.nan], [1.0], [np.nan])[0]


def _wide(cells: list[tuple[int, str, float, float, float]]) -> pd.DataFrame:
    """(table, controller, published, member a, member b) per cell."""
    rows = [
        {"experiment": "e", "table": t, "row": str(i), "controller": c, "metric": "rmse_nm",
         "published": p, "simulated_a": a, "simulated_b": b}
        for i, (t, c, p, a, b) in enumerate(cells)
    ]  # fmt: skip
    return pd.DataFrame(rows)


def test_band_frame_orders_the_members_and_counts_published_at_the_ends():
    # member b below member a: low/high must not follow the member order
    wide = _wide([(4, "dfmrac", 4.0, 4.0, 1.0), (4, "dfmrac", 1.0, 4.0, 1.0),
                  (4, "dfmrac", 2.0, 4.0, 1.0), (4, "dfmrac", 5.0, 4.0, 1.0)])  # fmt: skip
    b = band_frame(wide, ["a", "b"])
    assert b["low"].tolist() == [1.0] * 4 and b["high"].tolist() == [4.0] * 4
    assert b["central"].tolist() == pytest.approx([2.0] * 4)
    assert b["width"].tolist() == [4.0] * 4
    assert b["inside"].tolist() == [True, True, True, False]


def test_coverage_per_group_counts_cells_independently():
    cells = [
        (4, "dfmrac", 2.0, 1.0, 3.0),  # adaptive, inside
        (6, "new_mrac", 3.0, 1.0, 3.0),  # adaptive, at the high end: inside
        (8, "mrac_un", 9.0, 1.0, 3.0),  # high-motion adaptive, outside
        (18, "dfmrac", 1.0, 1.0, 1.0),  # high-motion adaptive, zero-width band on it
        (19, "dfmrac_un", 2.0, np.nan, 3.0),  # high-motion adaptive, no band
        (9, "pi_sfc", 2.0, 2.0, 2.0),  # baseline, on a zero-width band
        (14, "old_mrac_machine", 0.5, 1.0, 2.0),  # baseline, below
        (3, "dfmrac", 1.5, 1.0, 2.0),  # a simulation table: overall only
    ]
    stats = coverage(band_frame(_wide(cells), ["a", "b"]))
    expect = {
        "overall": (8, 5, 1),
        "adaptive": (5, 3, 1),
        "high-motion adaptive": (3, 1, 1),
        "baseline": (2, 1, 0),
    }
    for name, (n, within, no_band) in expect.items():
        s = stats[name]
        assert (s["n"], s["inside"], s["no_band"]) == (n, within, no_band), name
        assert s["coverage"] == pytest.approx(within / n)
    # widths: 3, 3, 3, 1, -, 1, 2, 2 -> median 2 overall; baseline 1 and 2 -> 1.5
    assert stats["overall"]["median_width"] == pytest.approx(2.0)
    assert stats["baseline"]["median_width"] == pytest.approx(1.5)
    assert coverage_title(stats) == "coverage 5/8 = 62 %, median band width x2.00"


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(st.sampled_from([4, 8, 14, 18, 3]), st.sampled_from(["dfmrac", "pi_sfc"]),
                  positive, positive, positive),
        min_size=1,
        max_size=20,
    )
)  # fmt: skip
def test_overall_coverage_is_the_share_of_cells_between_min_and_max(cells):
    stats = coverage(band_frame(_wide(cells), ["a", "b"]))["overall"]
    within = sum(min(a, b) <= p <= max(a, b) for _, _, p, a, b in cells)
    assert (stats["n"], stats["inside"]) == (len(cells), within)
