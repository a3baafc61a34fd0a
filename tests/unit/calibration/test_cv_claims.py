"""The claims judged on a cross-validation's out-of-fold predictions (calibration.cv_claims).

The hand-made records hold the published cells of the six standard folds as their own
predictions, so every claim's simulated figure is its published one and the verdicts are
known: every reduction holds (it equals the published one), the Table 4 spread (66.4 %) is
above its 60 % bound, the 'un' extensions' 2.1 % is under its 15 %.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys

import pytest

from npmdm_cli.calibration import cv_claims as V
from npmdm_cli.calibration.protocol import FOLDS
from npmdm_cli.published import claims as C
from npmdm_cli.published.cell_source import SimulatedCells, published

REDUCTIONS = [0, 1, 3, 4, 5, 6, 7, 8]  # indices in C.CLAIMS
SPREAD, UN = 2, 9


def _cells(tables, scale=None):
    """The published cells of ``tables`` as predictions; ``scale(cell) -> factor``."""
    pub = published()
    pub = pub[pub["table"].isin(tables)]
    out = []
    for r in pub.itertuples():
        cell = {"table": int(r.table), "row": r.row_label, "controller": r.controller,
                "metric": r.metric, "published": float(r.value)}  # fmt: skip
        factor = scale(cell) if scale else 1.0
        out.append({**cell, "simulated": cell["published"] * factor, "ratio": factor})
    return out


def record(scale=None, folds=FOLDS):
    return {
        name: {"tables": list(ts), "status": "finished", "cells": _cells(ts, scale)}
        for name, ts in folds.items()
    }


def verdicts(folds, looked_at=()):
    return list(V.out_of_fold_claims(folds, looked_at)["verdict"])


def test_published_cells_as_predictions_give_the_published_figures():
    t = V.out_of_fold_claims(record())
    for i in (*REDUCTIONS, SPREAD, UN):
        assert t.loc[i, "simulated"] == t.loc[i, "published"], C.CLAIMS[i].text
    v = list(t["verdict"])
    assert [v[i] for i in REDUCTIONS] == [V.HOLDS] * len(REDUCTIONS)
    assert v[SPREAD] == V.HOLDS and v[UN] == V.HOLDS  # the published figures reproduced
    assert v[10:] == [V.NOT_CELLS] * 3
    rec = V.claims_record(record())
    assert (rec["holds"], rec["scorable"], rec["not_scorable"], rec["not_cell_based"]) == (
        10, 10, 0, 3
    )  # fmt: skip
    assert "+-20 points" in rec["bar"]


def test_a_reduction_beyond_20_points_either_way_fails():
    """Tables 18/19's new controllers predicted 10x too small: the max-error reduction
    1 - 0.1 (1 - 0.704) = 97.0 % is more than 20 points above the published 70.4 % (the
    RMSE one, 98.0 %, is within 20 of 80.4 %); 3x too large: 11.2 % and 41.2 %, both more
    than 20 points below."""
    new = set(C.NEW)

    def scaled(factor):
        return lambda c: factor if c["table"] in (18, 19) and c["controller"] in new else 1.0

    t = V.out_of_fold_claims(record(scaled(0.1)))
    assert list(t.loc[[7, 8], "verdict"]) == [V.FAILS, V.HOLDS]
    assert list(t.loc[[7, 8], "simulated"]) == pytest.approx([97.0, 98.0], abs=0.3)
    t = V.out_of_fold_claims(record(scaled(3.0)))
    assert list(t.loc[[7, 8], "verdict"]) == [V.FAILS, V.FAILS]
    assert list(t.loc[[7, 8], "simulated"]) == pytest.approx([11.2, 41.2], abs=0.3)
    assert t.loc[3, "verdict"] == V.HOLDS  # Table 8 untouched
    # just inside: 1.5x too large gives 55.7 % (>= 50.4) and 70.7 % (>= 60.4)
    t = V.out_of_fold_claims(record(scaled(1.5)))
    assert list(t.loc[[7, 8], "verdict"]) == [V.HOLDS, V.HOLDS]


def test_each_cell_comes_from_the_fold_that_held_it_out():
    """Fold t67's fit also predicted Tables 18/19 (cells it trained on: in-sample, here
    exact); the claims must read Tables 18/19 from fold t1819 (here 3x off), not t67."""
    new = set(C.NEW)
    folds = record(lambda c: 3.0 if c["table"] in (18, 19) and c["controller"] in new else 1.0)
    folds = {"t67": folds.pop("t67"), **folds}  # t67 first: a pivot's 'first' would take it
    folds["t67"]["cells"] += _cells((18, 19))
    assert verdicts(folds)[7:9] == [V.FAILS, V.FAILS]
    cells = V.out_of_fold_cells(folds)
    assert set(cells.loc[cells["fold"] == "t67", "table"]) == {6, 7}


def test_a_claim_in_a_looked_at_fold_is_not_scorable_but_shown():
    t = V.out_of_fold_claims(record(), looked_at=["t1819"])
    assert list(t.loc[[7, 8, 9], "verdict"]) == [V.NOT_SCORABLE] * 3
    assert t.loc[7, "holds"] is None and "looked at: t1819" in t.loc[7, "note"]
    assert "shown, not scored: it would hold" in t.loc[7, "note"]
    assert t.loc[7, "simulated"] == t.loc[7, "published"]
    rec = V.claims_record(record(), looked_at=["t1819", "t45"])
    # t45 takes the Table 4/5 claims (three), t1819 two, the 'un' claim spans both
    assert (rec["holds"], rec["scorable"], rec["not_scorable"]) == (4, 4, 6)


def test_a_fold_not_run_or_a_missing_cell_makes_its_claims_not_scorable():
    folds = record()
    del folds["t45"]
    t = V.out_of_fold_claims(folds)
    assert list(t.loc[[0, 1, 2, 9], "verdict"]) == [V.NOT_SCORABLE] * 4
    assert "not run or not finished: t45" in t.loc[0, "note"]
    assert t.loc[3, "verdict"] == V.HOLDS
    folds = record()
    folds["t89"]["cells"] = [
        c for c in folds["t89"]["cells"] if not (c["table"] == 8 and c["row"] == "2")
    ]
    t = V.out_of_fold_claims(folds)
    assert list(t.loc[[3, 5], "verdict"]) == [V.NOT_SCORABLE] * 2
    assert "published cell(s) without a value" in t.loc[3, "note"]
    assert t.loc[4, "verdict"] == V.HOLDS  # Table 9 complete
    folds = record()
    folds["t1819"]["status"] = "interrupted"
    assert verdicts(folds)[7:10] == [V.NOT_SCORABLE] * 3


def test_simulated_cells_refuse_a_cell_without_a_value():
    cells = _cells((9,))
    cells[0]["simulated"] = None
    import pandas as pd

    with pytest.raises(ValueError, match="1 published cell"):
        SimulatedCells(pd.DataFrame(cells)).table(9, "rmse_nm")


def test_no_out_of_fold_prediction_is_refused():
    folds = record()
    for f in folds.values():
        f["status"] = "interrupted"
    with pytest.raises(V.NoOutOfFold):
        V.out_of_fold_claims(folds)


def test_crossval_cli_prints_the_claims_and_refuses_a_record_without_predictions(tmp_path):
    """The record's top-level ``cells`` (a refit on every fold: in-sample, here exact) must
    not stand in for the folds' predictions (Tables 18/19 3x off: both claims fail)."""
    new = set(C.NEW)
    folds = record(lambda c: 3.0 if c["table"] in (18, 19) and c["controller"] in new else 1.0)
    doc = {"name": "hand", "folds": folds, "cross_validation": {"looked_at": ["t45"]}}
    doc["cells"] = _cells([t for ts in FOLDS.values() for t in ts])
    (tmp_path / "hand.json").write_text(json.dumps(doc))
    cmd = [sys.executable, "-m", "npmdm_cli.cli", "crossval"]
    r = subprocess.run(
        [*cmd, str(tmp_path / "hand.json"), "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "hand                   4 of 6 scorable hold, 4 not scorable, 3 not cell-based" in (
        r.stdout
    )
    assert (tmp_path / "o" / "claims.csv").is_file()
    saved = json.loads((tmp_path / "o" / "crossval.json").read_text())
    assert saved["claims"]["hand"]["holds"] == 4
    bad = copy.deepcopy(doc)
    for f in bad["folds"].values():
        f["cells"] = []
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    r = subprocess.run([*cmd, str(tmp_path / "bad.json")], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1 and "no finished fold with out-of-fold" in r.stderr
    for folds in ([1, 2], {"t45": {"cells": {"table": [4]}, "status": "done"}}):  # malformed
        (tmp_path / "bad.json").write_text(json.dumps({**doc, "folds": folds}))
        r = subprocess.run([*cmd, str(tmp_path / "bad.json")], capture_output=True, text=True)
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        assert r.stderr.count("\n") == 1


def test_every_claim_is_cell_based_or_says_why_not():
    for c in C.CLAIMS:
        assert bool(c.tables) != bool(c.not_cells), c.text
    assert [i for i, c in enumerate(C.CLAIMS) if not c.tables] == [10, 11, 12]
    assert C.CLAIMS[UN].tables == (4, 5, 6, 7, 8, 9, 18, 19)


def test_a_bound_claim_fails_out_of_fold_when_it_misses_the_published_figure():
    """Every Table 4 controller predicted at PI-SFC's published value: the predicted spread
    up to 1 um is 0 %, under the text's 60 % bar, but more than 20 points from the published
    66.4 %: the prediction does not reproduce the thesis's cells (one-sided it held)."""
    pub = published()
    pi = pub[(pub["table"] == 4) & (pub["controller"] == "pi_sfc")]
    pi = pi.set_index(["row_label", "metric"])["value"]
    folds = record()
    for c in folds["t45"]["cells"]:
        if c["table"] == 4:
            c["simulated"] = float(pi[(c["row"], c["metric"])])
    t = V.out_of_fold_claims(folds)
    assert t.loc[SPREAD, "simulated"] == 0.0 and t.loc[SPREAD, "published"] == 66.4
    assert t.loc[SPREAD, "verdict"] == V.FAILS
    assert "which the published value misses" in t.loc[SPREAD, "criterion"]
    assert "within +-20 points of the published one" in V.BAR
