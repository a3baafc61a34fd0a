"""Tests of npmdm_cli.report.pages on synthetic `npmdm run` outputs."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import pytest

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.report.pages import report_all, report_experiment
from npmdm_cli.report.tables import TABLE_METRICS

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
CONTROLLERS = ["pi_sfc", "dfmrac"]  # manifest order, deliberately not alphabetical
AMPLITUDES = [1e-6, 1e-5, 1e-4, 1e-3]  # spans 1000x -> log-log plot


def _metrics(value: float) -> dict[str, float]:
    return {c: value * (j + 1) for j, c in enumerate(METRIC_COLUMNS)}


def _write_experiment(
    root: Path,
    name: str,
    sweep: dict[str, list] | None = None,
    failed: tuple[str, int] | None = ("dfmrac", 2),
) -> Path:
    """runs.csv + manifest.json; `failed` = (controller, sweep index) of a failed run."""
    sweep = {"reference.amplitude_m": AMPLITUDES} if sweep is None else sweep
    keys = list(sweep)
    combos = list(zip(*sweep.values(), strict=True)) if keys else [()]
    rows = []
    for i, combo in enumerate(combos):
        for c in CONTROLLERS:
            is_failed = failed == (c, i)
            row = {
                "run_key": f"{name}-{c}-{i:03d}",
                "controller": c,
                "status": "failed" if is_failed else "ok",
                "reason": "diverged: |x1| > 1 m" if is_failed else "",
                **dict(zip(keys, combo, strict=True)),
            }
            value = 10.0 * (i + 1) * (1 if c == "pi_sfc" else 0.1)
            row.update(dict.fromkeys(METRIC_COLUMNS, math.nan) if is_failed else _metrics(value))
            rows.append(row)
    d = root / name
    d.mkdir(parents=True)
    # Rows deliberately not grouped by controller, as a parallel runner might write them.
    pd.DataFrame(rows[::-1]).to_csv(d / "runs.csv", index=False)
    (d / "manifest.json").write_text(
        json.dumps({"experiment": name, "sweep_keys": keys, "controllers": CONTROLLERS})
    )
    return d


def _read_table(path: Path, n_index: int = 1) -> pd.DataFrame:
    return pd.read_csv(path, index_col=list(range(n_index)))


def _assert_png(path: Path) -> None:
    assert path.is_file()
    data = path.read_bytes()
    assert len(data) > 1000
    assert data.startswith(PNG_MAGIC)


def test_report_experiment_one_sweep_key(tmp_path):
    d = _write_experiment(tmp_path, "sine_amplitude")
    written = report_experiment(d)

    expected = [d / "tables" / f"{m}.csv" for m in TABLE_METRICS]
    expected += [d / "tables" / "failed.csv", d / "tables" / "README.md"]
    expected += [d / "plots" / "errors.png"]
    assert written == expected
    assert all(p.is_file() for p in written)

    for metric in TABLE_METRICS:
        table = _read_table(d / "tables" / f"{metric}.csv")
        assert table.shape == (len(AMPLITUDES), len(CONTROLLERS))
        assert table.index.name == "reference.amplitude_m"
        assert table.index.tolist() == pytest.approx(AMPLITUDES)  # sorted, not file order
        assert table.columns.tolist() == CONTROLLERS
        j = METRIC_COLUMNS.index(metric) + 1
        for i in range(len(AMPLITUDES)):
            assert table["pi_sfc"].iloc[i] == pytest.approx(10.0 * (i + 1) * j)
            if i != 2:
                assert table["dfmrac"].iloc[i] == pytest.approx(1.0 * (i + 1) * j)
        assert math.isnan(table["dfmrac"].iloc[2])

    # The failed cell is literally empty in the CSV.
    lines = (d / "tables" / "max_error_nm.csv").read_text().splitlines()
    assert lines[0] == "reference.amplitude_m,pi_sfc,dfmrac"
    assert lines[3].endswith(",")

    failed = pd.read_csv(d / "tables" / "failed.csv")
    assert failed.columns.tolist() == ["run_key", "controller", "reason"]
    assert failed.to_dict("records") == [
        {
            "run_key": "sine_amplitude-dfmrac-002",
            "controller": "dfmrac",
            "reason": "diverged: |x1| > 1 m",
        }
    ]
    _assert_png(d / "plots" / "errors.png")


def test_failed_run_with_finite_metrics_is_still_blank(tmp_path):
    d = _write_experiment(tmp_path, "exp", failed=None)
    runs = pd.read_csv(d / "runs.csv", dtype={"reason": str})
    runs.loc[0, ["status", "reason"]] = ["failed", "timeout"]
    runs.to_csv(d / "runs.csv", index=False)
    report_experiment(d)
    table = _read_table(d / "tables" / "rmse_nm.csv")
    row = runs.loc[0]
    assert math.isnan(table.loc[row["reference.amplitude_m"], row["controller"]])
    assert table.notna().sum().sum() == table.size - 1


def test_no_failures_removes_stale_failed_csv(tmp_path):
    d = _write_experiment(tmp_path, "exp", failed=None)
    (d / "tables").mkdir()
    (d / "tables" / "failed.csv").write_text("run_key,controller,reason\nold,x,y\n")
    written = report_experiment(d)
    assert not (d / "tables" / "failed.csv").exists()
    assert d / "tables" / "failed.csv" not in written
    assert len(written) == len(TABLE_METRICS) + 2  # and tables/README.md, errors.png


def test_no_sweep_key_single_row_and_bar_chart(tmp_path):
    d = _write_experiment(tmp_path, "multistep", sweep={}, failed=None)
    report_experiment(d)
    table = _read_table(d / "tables" / "max_error_nm.csv")
    assert table.shape == (1, 2)
    assert table.index.tolist() == ["-"]
    assert table.columns.tolist() == CONTROLLERS
    _assert_png(d / "plots" / "errors.png")


def test_two_sweep_keys_multiindex(tmp_path):
    sweep = {
        "reference.amplitude_m": [1e-3, 1e-3, 1e-3, 5e-3, 5e-3, 5e-3],
        "reference.frequency_hz": [0.25, 1.0, 2.0, 0.25, 1.0, 2.0],
    }
    d = _write_experiment(tmp_path, "grid", sweep=sweep, failed=("pi_sfc", 4))
    report_experiment(d)
    table = _read_table(d / "tables" / "rmse_nm.csv", n_index=2)
    assert table.shape == (6, 2)
    assert list(table.index.names) == list(sweep)
    assert table.index.tolist() == list(zip(*sweep.values(), strict=True))
    assert table.columns.tolist() == CONTROLLERS
    assert math.isnan(table.loc[(5e-3, 1.0), "pi_sfc"])
    _assert_png(d / "plots" / "errors.png")


def test_linear_axes_for_narrow_sweep(tmp_path):
    d = _write_experiment(
        tmp_path, "narrow", sweep={"reference.frequency_hz": [0.25, 0.5, 1.0, 2.0]}
    )
    paths = report_experiment(d)
    _assert_png(paths[-1])


def test_missing_inputs_raise(tmp_path):
    with pytest.raises(FileNotFoundError, match="runs.csv"):
        report_experiment(tmp_path)
    d = _write_experiment(tmp_path, "exp")
    runs = pd.read_csv(d / "runs.csv").drop(columns="rmse_nm")
    runs.to_csv(d / "runs.csv", index=False)
    with pytest.raises(ValueError, match="rmse_nm"):
        report_experiment(d)


def test_duplicate_cells_raise(tmp_path):
    d = _write_experiment(tmp_path, "exp")
    runs = pd.read_csv(d / "runs.csv")
    pd.concat([runs, runs.iloc[[0]]]).to_csv(d / "runs.csv", index=False)
    with pytest.raises(ValueError, match="ambiguous"):
        report_experiment(d)


def test_report_all_two_experiments(tmp_path):
    _write_experiment(
        tmp_path, "b_sine_frequency", sweep={"reference.frequency_hz": [0.25, 2]}, failed=None
    )
    _write_experiment(tmp_path, "a_sine_amplitude")
    (tmp_path / "not_an_experiment").mkdir()
    (tmp_path / "README.md").write_text("results\n")
    written = report_all(tmp_path)
    # a: tables + failed.csv + README.md + png; b (no failure): tables + README.md + png.
    assert len(written) == (len(TABLE_METRICS) + 3) + (len(TABLE_METRICS) + 2)
    assert {p.parent.parent.name for p in written} == {"a_sine_amplitude", "b_sine_frequency"}
    assert written[0].parent.parent.name == "a_sine_amplitude"
    for name in ("a_sine_amplitude", "b_sine_frequency"):
        _assert_png(tmp_path / name / "plots" / "errors.png")


def test_report_all_empty_root_raises(tmp_path):
    with pytest.raises(FileNotFoundError, match="runs.csv"):
        report_all(tmp_path)
    (tmp_path / "empty_experiment").mkdir()
    with pytest.raises(FileNotFoundError, match="no experiment results"):
        report_all(tmp_path)
    with pytest.raises(FileNotFoundError):
        report_all(tmp_path / "does_not_exist")
