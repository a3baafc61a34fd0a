"""``npmdm tune --check``: the comparison against its committed expectation (rtol 1 %)."""

from __future__ import annotations

import pandas as pd

from npmdm_cli.tuning import check


def _table(tuned: float = 0.9, extra: bool = False) -> pd.DataFrame:
    rows = [
        {"group": "held_out", "scenario": "s", "model": "m", "metric": "rmse_nm",
         "runs": 2, "baseline": 1.0, "tuned": tuned, "ratio": tuned},
        {"group": "held_out", "scenario": "s", "model": "m", "metric": "max_error_nm",
         "runs": 2, "baseline": 4.0, "tuned": 3.0, "ratio": 0.75},
    ]  # fmt: skip
    if extra:
        rows.append({**rows[0], "scenario": "t"})
    return pd.DataFrame(rows)


def test_update_then_check_passes_and_a_drift_fails(tmp_path):
    config = tmp_path / "configs" / "tune" / "x.yaml"
    config.parent.mkdir(parents=True)
    out = tmp_path / "results" / "x"
    out.mkdir(parents=True)
    _table().to_csv(out / "comparison.csv", index=False)
    lines: list[str] = []
    assert check.update_expected(config, out, echo=lines.append) == check.expected_path(config)
    assert check.expected_path(config) == tmp_path / "configs" / "tune" / "expected" / "x.csv"
    assert check.check(config, out, echo=lines.append) == 0 and "no drift" in lines[-1]
    _table(tuned=0.9 * 1.009).to_csv(out / "comparison.csv", index=False)  # inside 1 %
    assert check.check(config, out, echo=lines.append) == 0
    _table(tuned=0.9 * 1.02).to_csv(out / "comparison.csv", index=False)  # 2 % off
    lines.clear()
    assert check.check(config, out, echo=lines.append) == 1
    assert any("held_out / s / m / rmse_nm: tuned 0.918 against 0.9 expected" in x for x in lines)


def test_a_row_only_on_one_side_is_drift_and_no_expectation_fails(tmp_path):
    found, expected = _table(extra=True), _table()
    assert check.drift(found, expected) == ["held_out / t / m / rmse_nm: only in this run"]
    assert check.drift(expected, found) == ["held_out / t / m / rmse_nm: only in the expectation"]
    lines: list[str] = []
    out = tmp_path / "o"
    out.mkdir()
    _table().to_csv(out / "comparison.csv", index=False)
    assert check.check(tmp_path / "none.yaml", out, echo=lines.append) == 1
    assert "no expectation" in lines[0] and "--update-expected" in lines[0]
