"""Checks of the transcribed thesis tables (npmdm_cli/data/published.csv)."""

import math

import pandas as pd
import pytest

from npmdm_cli.published.tables import (
    CONTROLLERS,
    DATA_PATH,
    METRICS,
    TABLES,
    load_published,
    table,
)

MAX, RMS = "max_error_nm", "rmse_nm"

SIX = ["PI-SFC", "old MRAC", "new MRAC", "MRAC un", "DFMRAC", "DFMRAC un"]
THREE = ["old MRAC", "new MRAC", "DFMRAC"]
AMPS_UM = ["0.05", "0.1", "0.5", "1", "5", "10", "50", "100", "500", "1000", "5000"]
FREQS = ["0.25", "0.5", "0.75", "1", "1.25", "1.5", "1.75", "2"]
VELS = ["1", "1.5", "2", "2.5", "3", "3.5", "4", "4.5", "5"]

# (table, metric) -> (printed row labels in printed order, printed column labels).
SHAPES = {
    # Tables 2, 3: 3 controllers (rows) x 2 metric columns -> 3 x 1 per metric.
    (2, RMS): (["old MRAC", "new MRAC", "DFMRAC"], ["RMSE (nm)"]),
    (2, MAX): (["old MRAC", "new MRAC", "DFMRAC"], ["Maximum error (nm)"]),
    (3, RMS): (["old MRAC", "new MRAC", "DFMRAC"], ["RMSE (nm)"]),
    (3, MAX): (["old MRAC", "new MRAC", "DFMRAC"], ["Maximum error (nm)"]),
    # Tables 4, 5: 11 amplitudes (0.05 ... 5000 um) x 6 controllers = 66 cells each.
    (4, MAX): (AMPS_UM, SIX),
    (5, RMS): (AMPS_UM, SIX),
    # Tables 6-9: 8 frequencies (0.25 ... 2 Hz) x 6 controllers = 48 cells each.
    (6, MAX): (FREQS, SIX),
    (7, RMS): (FREQS, SIX),
    (8, MAX): (FREQS, SIX),
    # Table 9 prints the 0.5 Hz row before the 0.25 Hz row.
    (9, RMS): (["0.5", "0.25", *FREQS[2:]], SIX),
    # Table 13: 2 controllers (rows) x 2 metric columns -> 2 x 1 per metric.
    (13, RMS): (["MRAC _{un}", "DFMRAC _{un}"], ["RMSE (nm)"]),
    (13, MAX): (["MRAC _{un}", "DFMRAC _{un}"], ["Maximum error (nm)"]),
    # Tables 14, 15: 4 amplitudes (100 nm, 1 um, 1 mm, 4 mm) x 3 controllers = 12 cells each.
    (14, MAX): (["100 nm", "1 μm", "1 mm", "4 mm"], THREE),
    (15, RMS): (["100 nm", "1 μm", "1 mm", "4 mm"], THREE),
    # Tables 16, 17: 3 step tests (10 um, 1 mm, multi-step) x 3 controllers = 9 cells each.
    (16, MAX): (["10 μm", "1 mm", "Multi-step"], THREE),
    (17, RMS): (["10 μm", "1 mm", "Multi-step"], THREE),
    # Tables 18, 19: 9 velocities (1 ... 5 mm/s) x 6 controllers = 54 cells each.
    (18, MAX): (VELS, SIX),
    (19, RMS): (VELS, SIX),
}

# (table, metric, row_label, column_label) -> printed value, copied from the thesis text.
SPOTS = [
    (2, RMS, "old MRAC", "RMSE (nm)", 0.046),
    (2, RMS, "new MRAC", "RMSE (nm)", 0.033),
    (2, MAX, "DFMRAC", "Maximum error (nm)", 0.972),
    (3, RMS, "DFMRAC", "RMSE (nm)", 3.315),
    (3, MAX, "old MRAC", "Maximum error (nm)", 12.508),
    (3, MAX, "new MRAC", "Maximum error (nm)", 12.836),
    (4, MAX, "5000", "PI-SFC", 1632.70),
    (4, MAX, "0.05", "MRAC un", 3.34),
    (4, MAX, "100", "DFMRAC un", 12.58),
    (4, MAX, "1000", "MRAC un", 74.42),
    (5, RMS, "0.05", "new MRAC", 0.88),
    (5, RMS, "100", "old MRAC", 16.23),
    (5, RMS, "5000", "DFMRAC un", 119.47),
    (6, MAX, "0.25", "old MRAC", 3.959),
    (6, MAX, "0.75", "DFMRAC un", 1.924),
    (6, MAX, "2", "old MRAC", 10.848),
    (7, RMS, "0.25", "MRAC un", 0.80),
    (7, RMS, "1.25", "old MRAC", 1.68),
    (7, RMS, "2", "DFMRAC", 1.04),
    (8, MAX, "0.25", "DFMRAC", 77.14),
    (8, MAX, "1.5", "PI-SFC", 11806.81),
    (8, MAX, "2", "DFMRAC un", 671.64),
    (9, RMS, "0.5", "PI-SFC", 931.85),
    (9, RMS, "0.25", "PI-SFC", 236.23),
    (9, RMS, "0.25", "DFMRAC un", 21.11),
    (9, RMS, "1.75", "old MRAC", 11133.06),
    (13, RMS, "MRAC _{un}", "RMSE (nm)", 3.28),
    (13, MAX, "MRAC _{un}", "Maximum error (nm)", 14.34),
    (13, MAX, "DFMRAC _{un}", "Maximum error (nm)", 13.94),
    (14, MAX, "100 nm", "old MRAC", 4.513),
    (14, MAX, "1 mm", "DFMRAC", 34.268),
    (14, MAX, "4 mm", "new MRAC", 230.407),
    (15, RMS, "1 μm", "old MRAC", 1.052),
    (15, RMS, "1 mm", "new MRAC", 6.536),
    (15, RMS, "4 mm", "DFMRAC", 47.343),
    (16, MAX, "10 μm", "old MRAC", 30.124),
    (16, MAX, "1 mm", "DFMRAC", 39.488),
    (16, MAX, "Multi-step", "new MRAC", 51.024),
    (17, RMS, "10 μm", "DFMRAC", 0.759),
    (17, RMS, "1 mm", "old MRAC", 52.383),
    (17, RMS, "Multi-step", "DFMRAC", 8.182),
    (18, MAX, "1", "PI-SFC", 387.08),
    (18, MAX, "4", "old MRAC", 1077.50),
    (18, MAX, "5", "DFMRAC un", 420.17),
    (19, RMS, "1", "new MRAC", 16.82),
    (19, RMS, "4.5", "DFMRAC un", 49.56),
    (19, RMS, "5", "DFMRAC un", 52.96),
]

# (table, row_label) -> row_key, row_value in SI units.
ROW_VALUES = [
    (4, "0.05", "reference.amplitude_m", 5e-8),
    (5, "5000", "reference.amplitude_m", 5e-3),
    (6, "0.75", "reference.frequency_hz", 0.75),
    (9, "0.5", "reference.frequency_hz", 0.5),
    (9, "0.25", "reference.frequency_hz", 0.25),
    (14, "100 nm", "reference.amplitude_m", 1e-7),
    (15, "1 μm", "reference.amplitude_m", 1e-6),
    (14, "4 mm", "reference.amplitude_m", 4e-3),
    (16, "10 μm", "reference.height_m", 1e-5),
    (17, "1 mm", "reference.height_m", 1e-3),
    (18, "1", "reference.v_max_m_s", 1e-3),
    (19, "4.5", "reference.v_max_m_s", 4.5e-3),
]


@pytest.fixture(scope="module")
def df() -> pd.DataFrame:
    return load_published()


def test_data_file_ships_in_package():
    assert DATA_PATH.name == "published.csv"
    assert DATA_PATH.is_file()


def test_dtypes(df):
    assert df["table"].dtype == "int64"
    assert df["row_value"].dtype == "float64"
    assert df["value"].dtype == "float64"
    for col in ("metric", "row_label", "row_key", "column_label", "controller", "unit", "note"):
        assert all(isinstance(v, str) for v in df[col]), col


def test_tables_and_captions(df):
    assert set(TABLES) == {2, 3, 4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18, 19}
    assert set(df["table"]) == set(TABLES)
    assert {t for t, _ in SHAPES} == set(TABLES)
    assert TABLES[4] == "Maximum error values in nm of the changing sine amplitude test."


def test_no_cells_outside_expected_shapes(df):
    got = set(zip(df["table"], df["metric"], strict=True))
    assert got == set(SHAPES)
    assert len(df) == sum(len(r) * len(c) for r, c in SHAPES.values()) == 490


@pytest.mark.parametrize(("n", "metric"), sorted(SHAPES))
def test_shape(n, metric):
    rows, cols = SHAPES[(n, metric)]
    t = table(n, metric)
    assert len(t) == len(rows) * len(cols)
    # Printed order: row by row, column by column.
    assert list(t["row_label"]) == [r for r in rows for _ in cols]
    assert list(t["column_label"]) == cols * len(rows)
    grid = t.pivot(index="row_label", columns="column_label", values="value")
    assert grid.shape == (len(rows), len(cols))
    assert not grid.isna().to_numpy().any()


@pytest.mark.parametrize(("n", "metric", "row", "col", "expected"), SPOTS)
def test_spot_values(df, n, metric, row, col, expected):
    sel = df[
        (df["table"] == n)
        & (df["metric"] == metric)
        & (df["row_label"] == row)
        & (df["column_label"] == col)
    ]
    assert len(sel) == 1
    assert sel["value"].iloc[0] == pytest.approx(expected, rel=0, abs=1e-12)


def test_at_least_three_spots_per_table():
    counts = pd.Series([s[0] for s in SPOTS]).value_counts()
    assert all(counts.get(n, 0) >= 3 for n in TABLES)


@pytest.mark.parametrize(("n", "row", "key", "value"), ROW_VALUES)
def test_row_values(df, n, row, key, value):
    sel = df[(df["table"] == n) & (df["row_label"] == row)]
    assert len(sel) > 0
    assert set(sel["row_key"]) == {key}
    assert sel["row_value"].to_numpy() == pytest.approx(value, rel=1e-12)


def test_units_and_metrics(df):
    assert set(df["unit"]) == {"nm"}
    assert set(df["metric"]) <= set(METRICS)
    assert (df["value"] > 0).all()


def test_row_values_positive_where_set(df):
    has_key = df["row_key"] != ""
    assert df.loc[has_key, "row_value"].notna().all()
    assert (df.loc[has_key, "row_value"] > 0).all()
    assert df.loc[~has_key, "row_value"].isna().all()
    # Rows without a varied value: controller rows (2, 3, 13) and the multi-step row.
    no_key = df.loc[~has_key, ["table", "row_label"]].drop_duplicates()
    assert set(no_key["table"]) == {2, 3, 13, 16, 17}
    assert set(no_key.loc[no_key["table"].isin([16, 17]), "row_label"]) == {"Multi-step"}


def test_controller_names(df):
    assert set(df["controller"]) <= set(CONTROLLERS)
    # Chapter 4 / A.2 simulations use our old MRAC; Chapter 5 / A.3 the machine's.
    old = df[df["controller"].isin(["old_mrac", "old_mrac_machine"])]
    for n, ctrl in zip(old["table"], old["controller"], strict=True):
        assert ctrl == ("old_mrac" if n in (2, 3, 13) else "old_mrac_machine")
    mapping = {
        "PI-SFC": "pi_sfc",
        "new MRAC": "new_mrac",
        "MRAC un": "mrac_un",
        "DFMRAC": "dfmrac",
        "DFMRAC un": "dfmrac_un",
        "MRAC _{un}": "mrac_un",
        "DFMRAC _{un}": "dfmrac_un",
    }
    ctrl_rows = df["table"].isin([2, 3, 13])
    printed = df["row_label"].where(ctrl_rows, df["column_label"])
    for name, ctrl in zip(printed, df["controller"], strict=True):
        if name != "old MRAC":
            assert mapping[name] == ctrl


def test_no_duplicates(df):
    keys = ["table", "metric", "row_label", "column_label"]
    assert not df.duplicated(keys).any()


@pytest.mark.parametrize(("t_max", "t_rms"), [(4, 5), (6, 7), (8, 9), (14, 15), (16, 17), (18, 19)])
def test_rmse_not_above_max_error(t_max, t_rms):
    m = table(t_max, MAX).set_index(["row_label", "column_label"])["value"]
    r = table(t_rms, RMS).set_index(["row_label", "column_label"])["value"]
    assert set(m.index) == set(r.index)
    assert (r <= m.reindex(r.index)).all()


def test_rmse_not_above_max_error_controller_rows():
    for n in (2, 3, 13):
        m = table(n, MAX).set_index("row_label")["value"]
        r = table(n, RMS).set_index("row_label")["value"]
        assert (r <= m.reindex(r.index)).all()


def test_table9_order_is_noted():
    t = table(9)
    first = t[t["row_label"].isin(["0.5", "0.25"])]
    assert first.index.max() < 12
    assert all("out of order" in n for n in first["note"])


def test_table_arguments():
    with pytest.raises(KeyError):
        table(1)
    with pytest.raises(ValueError):
        table(4, "mae_nm")
    assert len(table(2)) == 6
    assert len(table(4, RMS)) == 0
    assert not math.isnan(table(18)["row_value"].iloc[0])
