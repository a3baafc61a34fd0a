"""``reproduce --check`` cannot pass by accident; ``--update-expected`` rewrites what changed."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from npmdm_cli.thesis import check as C


def _cells(values=(1.0, 2.0), experiment="exp_a"):
    return pd.DataFrame(
        {
            "experiment": experiment,
            "table": [4, 4][: len(values)],
            "row": ["1 mm", "2 mm"][: len(values)],
            "controller": "pi_sfc",
            "metric": "max_error_nm",
            "published": [1.0, 2.0][: len(values)],
            "simulated": list(values),
            "ratio": list(values),
        }
    )


def _claims(published=74.8, simulated=-19.6, holds=False, at_least=False):
    return pd.DataFrame(
        {
            "claim": ["a reduction", "a drift"],
            "source": ["5.1.1", "3.1"],
            "published": [published, "grow indefinitely"],
            "simulated": [simulated, "growth new MRAC 9.99x, DFMRAC 1.09x"],
            "criterion": ["+-20", "> 3x"],
            "holds": [holds, True],
            "at_least": [at_least, True],
            "note": ["", ""],
        }
    )


@pytest.fixture
def layout(tmp_path):
    exp, res = tmp_path / "expected", tmp_path / "results"
    exp.mkdir()
    res.mkdir()
    _cells().to_csv(exp / "reproduction.csv", index=False)
    _claims().to_csv(exp / "claims.csv", index=False)
    _claims().to_csv(res / "claims.csv", index=False)
    return exp, res


def test_the_same_run_passes(layout):
    exp, res = layout
    assert C.check(res, exp, _cells()) == []
    assert C.check(res, exp, _cells(values=(1.009, 2.0))) == []  # within 1 %


@pytest.mark.parametrize("how", ["missing", "empty", "header only"])
def test_a_missing_or_empty_expectation_fails(layout, how):
    exp, res = layout
    path = exp / "reproduction.csv"
    if how == "missing":
        path.unlink()
    elif how == "empty":
        path.write_text("")
    else:
        path.write_text(",".join(_cells().columns) + "\n")
    problems = C.check(res, exp, _cells())
    assert len(problems) == 1 and "no expectation" in problems[0]


def test_cells_missing_either_way_and_nan_expectations_fail(layout):
    exp, res = layout
    more = pd.concat([_cells(), _cells().assign(row="3 mm")], ignore_index=True)
    assert [p for p in C.check(res, exp, more) if "not in the expectation" in p]
    assert [p for p in C.check(res, exp, _cells(values=(1.0,))) if "not in the run" in p]
    _cells(values=(math.nan, 2.0)).to_csv(exp / "reproduction.csv", index=False)
    assert [p for p in C.check(res, exp, _cells()) if "not a number" in p]


def test_a_drifted_cell_fails(layout):
    exp, res = layout
    (p,) = C.check(res, exp, _cells(values=(1.02, 2.0)))
    assert "expected 1 +- 1%" in p


def test_a_claim_is_checked_by_its_numbers_and_both_verdicts(layout):
    exp, res = layout
    # the claims' arithmetic x1.1 (mutant M5): the verdict is the same, the figures are not
    _claims(published=74.8 * 1.1, simulated=-19.6 * 1.1).to_csv(res / "claims.csv", index=False)
    problems = C.check(res, exp, _cells())
    assert len(problems) == 2 and all("expected" in p for p in problems)
    _claims(holds=True).to_csv(res / "claims.csv", index=False)
    (p,) = C.check(res, exp, _cells())
    assert "holds=True (expected False)" in p
    _claims(at_least=True).to_csv(res / "claims.csv", index=False)
    (p,) = C.check(res, exp, _cells())
    assert "at_least=True" in p
    # a number inside a text figure
    text = _claims()
    text.loc[1, "simulated"] = "growth new MRAC 9.99x, DFMRAC 1.5x"
    text.to_csv(res / "claims.csv", index=False)
    (p,) = C.check(res, exp, _cells())
    assert "a drift" in p


def test_a_claim_missing_from_the_expectation_fails(layout):
    exp, res = layout
    _claims().iloc[:1].to_csv(exp / "claims.csv", index=False)
    (p,) = C.check(res, exp, _cells())
    assert "not in the expectation" in p


def test_update_expected_rewrites_only_what_changed_and_prints_it(layout):
    exp, res = layout
    before_claims = (exp / "claims.csv").read_bytes()
    lines = C.write_expected(exp, _cells(values=(1.0, 2.5)), res / "claims.csv", lambda _: None)
    assert lines[0] == "reproduction.csv: 1 change(s)"
    assert "simulated: 2 -> 2.5" in lines[1] and "2 mm" in lines[1]
    assert "claims.csv: unchanged" in lines
    assert (exp / "claims.csv").read_bytes() == before_claims  # not rewritten
    new = pd.read_csv(exp / "reproduction.csv")
    assert new["simulated"].tolist() == [1.0, 2.5]
    # the same run again changes nothing
    lines = C.write_expected(exp, _cells(values=(1.0, 2.5)), res / "claims.csv", lambda _: None)
    assert lines[:2] == ["reproduction.csv: unchanged", "claims.csv: unchanged"]


def test_a_partial_update_keeps_the_other_experiments(layout):
    exp, res = layout
    both = pd.concat([_cells(), _cells(experiment="exp_b")], ignore_index=True)
    both.to_csv(exp / "reproduction.csv", index=False)
    C.write_expected(
        exp, _cells(values=(3.0, 2.0)), res / "claims.csv", lambda _: None, ran={"exp_a"}
    )
    new = pd.read_csv(exp / "reproduction.csv")
    assert sorted(new["experiment"].unique()) == ["exp_a", "exp_b"]
    assert new.loc[new["experiment"] == "exp_b", "simulated"].tolist() == [1.0, 2.0]
    assert new.loc[new["experiment"] == "exp_a", "simulated"].tolist() == [3.0, 2.0]
