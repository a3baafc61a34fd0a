"""The train / hold-out split of the calibration, enforced in code."""

from __future__ import annotations

import pytest

from npmdm_cli.calibration.protocol import (
    FIGURE60,
    PROTOCOLS,
    ProtocolViolation,
    assert_train_only,
    published_cells,
)

MACHINE = PROTOCOLS["machine"]
SIM = PROTOCOLS["thesis_simulation"]


def test_machine_training_is_old_columns_of_tables_4_to_9():
    cells = published_cells()
    split = [MACHINE.split(t, c) for t, c in zip(cells["table"], cells["controller"], strict=True)]
    cells = cells.assign(split=split)
    train = cells[cells["split"] == "train"]
    assert set(train["table"]) == {4, 5, 6, 7, 8, 9}
    assert set(train["controller"]) == {"pi_sfc", "old_mrac_machine"}
    expected = cells["table"].isin(range(4, 10)) & cells["controller"].isin(
        ["pi_sfc", "old_mrac_machine"]
    )
    assert (cells["split"] == "train").sum() == expected.sum() == 2 * (11 + 11 + 8 * 4)


def test_machine_holdout_is_new_columns_and_every_appendix_cell():
    cells = published_cells()
    for _, c in cells.iterrows():
        s = MACHINE.split(c["table"], c["controller"])
        if c["table"] in range(14, 20):
            assert s == "holdout"
        elif c["table"] in range(4, 10):
            assert s == (
                "train" if c["controller"] in ("pi_sfc", "old_mrac_machine") else "holdout"
            )
        else:  # Tables 2, 3, 13 and Figure 60 are simulations: outside the machine protocol
            assert s is None


def test_thesis_simulation_protocol():
    assert {SIM.split(t, "dfmrac") for t in (2, 3, 13, "fig60")} == {"train"}
    assert {SIM.split(t, "pi_sfc") for t in (*range(4, 10), *range(14, 20))} == {"holdout"}


def test_figure60_cells():
    cells = published_cells()
    fig = cells[cells["table"] == "fig60"]
    got = {(r["row_label"], r["metric"]): r["value"] for _, r in fig.iterrows()}
    assert got == {(k, m): v for k, m, v in FIGURE60}
    assert got[("classical", "max_error_nm")] == 40.24 and got[("snr", "rmse_nm")] == 5.83


def test_assert_train_only_refuses_a_holdout_cell():
    assert_train_only(MACHINE, [(4, "0.05", "pi_sfc", "max_error_nm")])
    with pytest.raises(ProtocolViolation):
        assert_train_only(
            MACHINE, [(4, "0.05", "pi_sfc", "max_error_nm"), (4, "0.05", "dfmrac", "max_error_nm")]
        )
    with pytest.raises(ProtocolViolation):
        assert_train_only(MACHINE, [(14, "1 mm", "old_mrac_machine", "max_error_nm")])


def test_machine_baseline_trains_every_baseline_column_and_no_adaptive_one():
    base = PROTOCOLS["machine_baseline"]
    assert base.split(18, "pi_sfc") == "train"
    assert base.split(16, "old_mrac_machine") == "train"
    assert base.split(4, "pi_sfc") == "train"
    assert base.split(19, "dfmrac") == "holdout"
    assert base.split(9, "new_mrac") == "holdout"
    assert base.split(2, "pi_sfc") is None
