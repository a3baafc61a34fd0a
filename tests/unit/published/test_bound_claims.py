"""Bound claims ("no significant difference", "no significant improvement") are two-sided by
the reductions' rule: the simulated statistic within 20 points of the published one; the
text's bar is the one-sided ``at_least``. The 'un' claim says how far apart the simulated
'un' laws and their base laws are.

The simulated cells are the published ones, rescaled per controller, given cell by cell
(:class:`~npmdm_cli.published.cell_source.SimulatedCells`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from npmdm_cli.published import claims as C
from npmdm_cli.published.cell_source import SimulatedCells, published

SPREAD, UN = 2, 9  # indices in C.CLAIMS


def cells(tables, like=None, factor=1.0) -> SimulatedCells:
    """The published cells of ``tables`` as simulated ones; with ``like`` (controller ->
    controller) a controller takes the published value of another one, times ``factor``."""
    pub = published()
    pub = pub[pub["table"].isin(tables) & (pub["row_key"] != "")]
    value = pub.set_index(["table", "row_label", "metric", "controller"])["value"]
    like = like or {}
    sim = [
        value[(r.table, r.row_label, r.metric, like[r.controller])] * factor
        if r.controller in like
        else r.value
        for r in pub.itertuples()
    ]
    return SimulatedCells(
        pd.DataFrame({"table": pub["table"], "row": pub["row_label"],
                      "controller": pub["controller"], "metric": pub["metric"],
                      "simulated": sim})
    )  # fmt: skip


UN_TABLES = tuple(t for _, t, _, _ in C.UN_EXPERIMENTS)
AS_BASE = {"mrac_un": "new_mrac", "dfmrac_un": "dfmrac"}


@pytest.mark.parametrize(
    ("simulated", "published", "holds", "at_least", "says"),
    [
        (0.8, 66.4, False, True, "which the published value misses"),  # Table 4, nominal
        (66.4, 66.4, True, False, "which the published value misses"),  # reproduces the table
        (46.4, 66.4, True, True, "(46.4 to 86.4 %)"),  # the edge is inside
        (0.0, 2.1, True, True, "which the published value meets"),
        (70.0, 2.1, False, False, "which the published value meets"),
        (60.0, 60.0, True, True, "which the published value meets"),
    ],
)
def test_bound_verdict_is_two_sided_on_the_published_figure(
    simulated, published, holds, at_least, says
):
    out = C.bound_verdict("largest spread between controllers", simulated, published, 60)
    assert (out["holds"], out["at_least"]) == (holds, at_least)
    assert out["criterion"].startswith(
        "largest spread between controllers: simulated within +-20 points of the published"
    )
    assert "text: <= 60 %" in out["criterion"] and says in out["criterion"]


def test_spread_claim_does_not_hold_where_the_published_tables_miss_the_bar():
    """Every controller at PI-SFC's value in the simulation (spread 0 %), the published
    spread 66.4 %: the simulation meets the 60 % bar, the thesis's own cells do not, so the
    simulation does not agree with them (one-sided it held)."""
    flat = cells((4,), {c: "pi_sfc" for c in (*C.OLD, *C.NEW)})
    out = C.CLAIMS[SPREAD].compute(flat)
    assert (out["published"], out["simulated"]) == (66.4, 0.0)
    assert out["holds"] is False and out["at_least"] is True
    assert "which the published value misses" in out["criterion"]


def test_un_claim_says_when_the_simulation_cannot_tell_the_laws_apart():
    """'un' laws 2e-5 above their base laws: the claim holds and its note says the
    simulation cannot tell them apart, with the gap computed; 10 % better: no such note.
    The criterion is the same whatever the simulation (it is fixed before looking at it),
    so the nominal's and a model's claims share it (claims_side_by_side.csv)."""
    out = C.CLAIMS[UN].compute(cells(UN_TABLES, AS_BASE, 1 + 2e-5))
    assert out["holds"] is True and out["published"] == 2.1
    assert "which the published value meets" in out["criterion"]
    assert "differ from their base laws by at most 2e-05 relative: the simulation cannot " \
        "tell them apart" in out["note"]  # fmt: skip
    gap = C.un_gap([pd.DataFrame({"mrac_un": [1.0, 3.3], "new_mrac": [1.0, 3.0],
                                  "dfmrac_un": [2.0, 2.0], "dfmrac": [2.0, 2.0]})])  # fmt: skip
    assert gap == pytest.approx(0.1)
    other = C.CLAIMS[UN].compute(cells(UN_TABLES, AS_BASE, 0.9))
    assert other["simulated"] == pytest.approx(10.0, abs=0.05)
    assert "by up to 0.1 relative" in other["note"]
    assert "cannot tell" not in other["note"]
    assert other["criterion"] == out["criterion"]
    assert "simulated: the un laws" not in out["criterion"]
    # the published side: the thesis's 'un' cells differ from their base laws by more
    published_gap = float(other["note"].rsplit("published: up to ", 1)[1].rstrip(")"))
    assert published_gap > C.INDISTINGUISHABLE


def test_un_gap_leaves_out_a_zero_base_cell_and_a_failed_run():
    """A base cell of 0 (inf) or a failed run (NaN) is no gap: the largest finite one is
    said, or "not computed" when there is none, never "up to nan"."""
    t = pd.DataFrame({"mrac_un": [1.0, 1.1, np.nan], "new_mrac": [0.0, 1.0, 1.0],
                      "dfmrac_un": [2.0, 2.0, 2.0], "dfmrac": [2.0, 2.0, 2.0]})  # fmt: skip
    assert C.un_gap([t]) == pytest.approx(0.1)
    assert np.isnan(C.un_gap([t.iloc[[0, 2]].assign(dfmrac=0.0)]))
    text = C.un_gap_text(C.un_gap([t.iloc[[0, 2]].assign(dfmrac=0.0)]), 0.29)
    assert "not computed" in text and "nan" not in text and "inf" not in text
    assert "up to 0.1 relative" in C.un_gap_text(C.un_gap([t]), 0.29)


def test_un_claim_is_two_sided_too():
    """At a 1 % bound the published 2.1 % misses the text's bar: a simulated 0 % meets it
    one-sided and reproduces the published figure (within 20 points) two-sided; a simulated
    30 % improvement meets neither."""
    out = C.unknown_input_claim(1)(cells(UN_TABLES, AS_BASE))
    assert out["published"] == 2.1 and out["simulated"] == 0.0
    assert out["holds"] is True and out["at_least"] is True
    assert "which the published value misses" in out["criterion"]
    out = C.unknown_input_claim(1)(cells(UN_TABLES, AS_BASE, 0.7))
    assert out["holds"] is False and out["at_least"] is False


def test_reduced_claim_names_its_published_side(tmp_path):
    """No table has a reduced column: the criterion says the published side is the
    figures' statement, with no number to check."""
    for exp in ("reduced_sine_5mm", "reduced_step_5mm_s"):
        (tmp_path / exp).mkdir()
        rows = [f"ok,{p},{v},{v}" for p, v in (("new_mrac", 10.0), ("new_mrac_reduced", 10.5),
                                                ("dfmrac", 5.0), ("dfmrac_reduced", 5.0))]  # fmt: skip
        (tmp_path / exp / "runs.csv").write_text(
            "status,preset,max_error_nm,rmse_nm\n" + "\n".join(rows) + "\n"
        )
    out = C.reduced_claim(10)(tmp_path)
    assert out["simulated"] == 5.0 and out["holds"] is True
    assert "no number to check" in out["criterion"]


def test_reduced_claim_says_when_the_simulation_cannot_tell_reduced_from_full(tmp_path):
    """Reduced presets within 3e-8 of the full ones: the claim holds and its note says the
    simulation cannot tell them apart (5 % apart: no such note)."""
    for factor, noted in ((1 + 3e-8, True), (1.05, False)):
        for exp in ("reduced_sine_5mm", "reduced_step_5mm_s"):
            (tmp_path / exp).mkdir(exist_ok=True)
            rows = [f"ok,{p},{v},{v}" for p, v in (("new_mrac", 10.0), ("new_mrac_reduced", 10.0 * factor),
                                                    ("dfmrac", 5.0), ("dfmrac_reduced", 5.0))]  # fmt: skip
            (tmp_path / exp / "runs.csv").write_text(
                "status,preset,max_error_nm,rmse_nm\n" + "\n".join(rows) + "\n"
            )
        out = C.reduced_claim(10)(tmp_path)
        assert out["holds"] is True
        assert ("cannot tell them apart" in out.get("note", "")) is noted
        if noted:
            assert "at most 3e-08 relative" in out["note"]
