"""Verdicts under a model say when they are in-sample, and the model is described by its
record (what it was fitted on), on the CLI and in the report."""

from __future__ import annotations

import json

import pandas as pd

from npmdm_cli.published.judged import (
    UNRECORDED,
    fit_records,
    fitted_text,
    in_sample_mark,
)
from npmdm_cli.report.index_page import verdict_blocks
from npmdm_cli.report.model_pages import _verdict
from npmdm_cli.thesis.calibrated import group_errors, summary_lines

BASELINE = "t89: Tables 8, 9 (pi_sfc, old_mrac_machine)"
ALL = "t89: Tables 8, 9 (pi_sfc, old_mrac_machine, dfmrac)"


def _cells(ratio: float = 1.0) -> pd.DataFrame:
    """Tables 8 and 9, three controllers, one row: every ratio ``ratio``."""
    rows = [
        {"experiment": "t89", "table": t, "row": "1", "controller": c, "metric": m,
         "published": 10.0, "simulated": 10.0 * ratio, "ratio": ratio}
        for t, m in ((8, "max_error_nm"), (9, "rmse_nm"))
        for c in ("pi_sfc", "old_mrac_machine", "dfmrac")
    ]  # fmt: skip
    return pd.DataFrame(rows)


def test_the_mark_follows_the_cells_the_record_fitted():
    cells = _cells()
    assert in_sample_mark([{"training": [ALL]}], cells, [8]) == (
        " (in-sample: the model was fitted on the columns of these cells (some rows))"
    )
    assert in_sample_mark([{"training": [BASELINE]}], cells, [8, 9]) == (
        " (partly in-sample: 4 of these 6 cells lie in columns the model was fitted on (some rows))"
    )
    other = [{"training": ["other: Tables 8 (dfmrac)"], "looked_at_tables": [9]}]
    assert in_sample_mark(other, cells, [8]) == ""  # another experiment's cells
    assert in_sample_mark(other, cells, [9]) == (
        " (its structure was chosen after looking at Table 9)"
    )
    # a looked-at table is named even where cells of it were fitted
    h3 = [{"training": [BASELINE], "looked_at_tables": ["9"]}]
    assert in_sample_mark(h3, cells, [8, 9]) == (
        " (partly in-sample: 4 of these 6 cells lie in columns the model was fitted on (some rows); its structure was "
        "chosen after looking at Table 9)"
    )
    assert in_sample_mark(None, cells, [8]) == f" {UNRECORDED}"
    assert in_sample_mark([{"training": [ALL]}], cells, []) == ""


def test_an_ensemble_stands_on_its_members_records(tmp_path):
    for name, training in (("a", [BASELINE]), ("b", ["t1415: Tables 14, 15 (new_mrac)"])):
        (tmp_path / name).mkdir()
        (tmp_path / name / "fit.json").write_text(json.dumps({"training": training}))
    (tmp_path / "ens").mkdir()
    (tmp_path / "ens" / "bands.json").write_text(json.dumps({"members": ["a", "b"]}))
    records = fit_records(tmp_path, "ens")
    assert len(records) == 2
    assert fitted_text(records) == (
        "Tables 8/9 (pi_sfc, old_mrac_machine); Tables 14/15 (new_mrac)"
    )
    assert fit_records(tmp_path, "none") == []


def test_the_report_marks_every_verdict_under_the_model_and_describes_it():
    cells = _cells()
    blocks = verdict_blocks(cells, ("m", cells), fit=[{"training": [ALL]}])
    text = json.dumps(blocks)
    assert "Reproduced under the model m: Tables 8, 9 (in-sample: the model was fitted on " \
        "the columns of these cells (some rows))" in text  # fmt: skip
    assert "reproduced under m: Tables 8, 9 (in-sample: the model was fitted on the columns" in text
    assert 'Reproduced under the nominal simulation: Tables 8, 9"' in text  # no mark
    assert "`m` was fitted on Tables 8/9 (pi_sfc, old_mrac_machine, dfmrac)" in text
    assert "baseline columns" not in text
    without = json.dumps(verdict_blocks(cells, ("m", cells), fit=[]))
    assert f"Tables 8, 9 {UNRECORDED}" in without
    assert "(`m` records none)" in without


def test_the_cli_marks_the_model_and_names_the_tables_that_ran(tmp_path):
    cells = _cells()
    wide = cells.drop(columns=["simulated", "ratio"]).assign(
        simulated_nominal=10.0, ratio_nominal=1.0, simulated_m=10.0, ratio_m=1.0
    )
    wide.to_csv(tmp_path / "side_by_side.csv", index=False)
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / "fit.json").write_text(json.dumps({"training": [ALL]}))
    from npmdm_cli.published.claims import CLAIMS

    t8 = next(c.text for c in CLAIMS if c.tables == (8,))
    pd.DataFrame({"claim": [t8], "holds_nominal": [False], "holds_m": [True]}).to_csv(
        tmp_path / "claims_side_by_side.csv", index=False
    )
    lines = summary_lines(tmp_path, "m")
    assert "  reproduced under m: Tables 8, 9 (in-sample: the model was fitted on the " \
        "columns of these cells (some rows))" in lines  # fmt: skip
    assert "  reproduced under the nominal simulation: Tables 8, 9" in lines
    assert "  claims holding (two-sided), nominal: 0 of 1 evaluated" in lines
    assert "  claims holding (two-sided), m: 1 of 1 evaluated (in-sample: the model was fitted " \
        "on the columns of these cells of their tables (some rows))" in lines  # fmt: skip
    groups = [line.split("  ")[1] for line in lines if line.startswith("  baseline columns")]
    assert groups == ["baseline columns, Tables 8/9"]  # not "Tables 4-9": only 8/9 ran
    g = group_errors(wide, "ratio_m").set_index("group")
    assert g.loc["baseline columns, Tables 4-9", "label"] == "baseline columns, Tables 8/9"
    assert g.loc["adaptive columns, Tables 8/9", "label"] == "adaptive columns, Tables 8/9"


def test_a_claim_left_out_under_a_model_says_not_judged_with_its_reason():
    why = "not judged: t89 ran with --set duration_s=2.0"
    assert _verdict("", why) == why
    assert _verdict("", "not run: needs t89") == "not run"
    assert _verdict(True, "") == "holds"
    # a computed claim's note is the model's own (the 'un' laws' gap), beside its verdict
    assert _verdict(True, "simulated: 1e-05 apart") == "holds; simulated: 1e-05 apart"


def test_the_claims_table_says_not_judged_in_both_verdict_columns():
    from npmdm_cli.report.index_page import _claims_blocks

    why = "not judged: t89 ran with --set duration_s=2.0"
    claims = pd.DataFrame([{"claim": "A beats B", "source": "Table 8", "published": 1.0,
                            "simulated": None, "criterion": "A < B", "holds": None,
                            "at_least": None, "note": why}])  # fmt: skip
    [(_, header, rows, _)] = _claims_blocks(claims)
    row = dict(zip(header, rows[0], strict=True))
    assert (row["verdict"], row["one-sided 'at least'"]) == ("not judged", "not judged")


def test_machine_h3_records_the_table_its_hypothesis_was_formed_on(tmp_path):
    """H3 was formed after looking at Table 9 (its overlay says so): its fit record names
    it though it has no cross-validation, machine_cv_h3 keeps its folds' tables, and machine
    the adaptive columns its dv placement was chosen after (Tables 4/5, 8/9)."""
    from npmdm_cli.calibration import registry
    from npmdm_cli.calibration.output import read_overlay
    from npmdm_cli.thesis.calibrated import write_fit_record

    looked = {}
    for name in ("machine_h3", "machine_cv_h3", "machine"):
        write_fit_record(tmp_path / name, read_overlay(registry.shipped()[name]))
        looked[name] = json.loads((tmp_path / name / "fit.json").read_text())["looked_at_tables"]
    assert looked["machine_h3"] == ["9"]
    assert looked["machine_cv_h3"] == ["4", "5", "8", "9", "14", "15", "18", "19"]
    assert looked["machine"] == ["4", "5", "8", "9"]


def test_the_model_section_describes_an_ensemble_by_its_members_fits(tmp_path):
    from npmdm_cli.report.model_pages import _fit_blocks

    for name, training in (("a", BASELINE), ("b", ALL)):
        (tmp_path / name).mkdir()
        doc = {"name": name, "training": [training], "looked_at_tables": ["9"] * (name == "a")}
        (tmp_path / name / "fit.json").write_text(json.dumps(doc))
    (tmp_path / "ens").mkdir()
    (tmp_path / "ens" / "bands.json").write_text(json.dumps({"members": ["a", "b"]}))
    [(_, text)] = _fit_blocks(tmp_path, "ens")
    assert "`ens` is an ensemble of `a`, `b`" in text
    assert f"`a` was fitted on `{BASELINE}`" in text and f"`b` was fitted on `{ALL}`" in text
    assert "Its structure was chosen after looking at Table 9" in text
    [(_, own)] = _fit_blocks(tmp_path, "a")
    assert own.startswith(f"**Fit, not prediction.** `a` was fitted on `{BASELINE}`")
    assert _fit_blocks(tmp_path, "none") == []


def test_the_model_section_lists_the_experiments_not_judged_under_it(tmp_path):
    """As reproduce --model prints them: a member's run with a --set of its own."""
    from npmdm_cli.report.model_pages import _not_judged_blocks

    m = {"experiment": "t89", "overrides": ["duration_s=0.5"], "model": {"name": "a"}}
    (tmp_path / "a" / "t89").mkdir(parents=True)
    (tmp_path / "a" / "t89" / "manifest.json").write_text(json.dumps(m))
    (tmp_path / "ens").mkdir()
    (tmp_path / "ens" / "bands.json").write_text(json.dumps({"members": ["a"]}))
    [(_, text)] = _not_judged_blocks(tmp_path, "ens")
    assert text == "**Not judged under `ens`:** t89 ran with --set duration_s=0.5."
    assert _not_judged_blocks(tmp_path, "a") == [
        ("p", "**Not judged under `a`:** t89 ran with --set duration_s=0.5.")
    ]
    m["overrides"] = []
    (tmp_path / "a" / "t89" / "manifest.json").write_text(json.dumps(m))
    assert _not_judged_blocks(tmp_path, "a") == []


def test_the_report_counts_the_models_claims_two_sided_with_their_in_sample_mark(tmp_path):
    """The model section's claims caption says two-sided and in-sample, as the CLI line."""
    from npmdm_cli.published.claims import CLAIMS
    from npmdm_cli.report.model_pages import model_blocks

    d = tmp_path / "models"
    (d / "m").mkdir(parents=True)
    cells = _cells()
    wide = cells.drop(columns=["simulated", "ratio"]).assign(
        simulated_nominal=10.0, ratio_nominal=1.0, simulated_m=10.0, ratio_m=1.0, row_value=1.0
    )
    wide.to_csv(d / "side_by_side.csv", index=False)
    (d / "m" / "fit.json").write_text(json.dumps({"training": [ALL]}))
    t8 = next(c.text for c in CLAIMS if c.tables == (8,))
    pd.DataFrame({"claim": [t8], "published": [1.0], "criterion": ["c"],
                  "simulated_nominal": [1.0], "holds_nominal": [False],
                  "simulated_m": [1.0], "holds_m": [True]}).to_csv(
        d / "claims_side_by_side.csv", index=False
    )  # fmt: skip
    blocks = model_blocks(tmp_path, "m", {8: "reference.frequency_hz"})
    caption = next(
        b[3]["caption"] for b in blocks if b[0] == "table" and b[3].get("id") == "model-claims"
    )
    assert caption == (
        "Claims per model; nominal: 0 of 1 hold two-sided, m: 1 of 1 hold two-sided (in-sample: "
        "the model was fitted on the columns of these cells of their tables (some rows))"
    )
