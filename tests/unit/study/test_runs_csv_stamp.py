"""runs.csv is rebuilt only when its records, its code or the file itself changed; the
versions in a manifest come from the packages' metadata; a recorded run's design is not
checked again."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.study import experiment, records
from npmdm_cli.study.matrix import expand

CFG = {
    "name": "stamp",
    "duration_s": 0.01,
    "controllers": ["pi_sfc", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    "sweep": {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
}


@pytest.fixture(scope="module")
def runs():
    return expand(CFG, "stamp.yaml")


def _rows(runs) -> dict[str, dict]:
    rows = {}
    for i, r in enumerate(runs):
        row = {"run_key": r.key, "controller": r.controller, "preset": r.ctrl.preset}
        row.update(r.swept, status="ok", reason="", noise_seed=str(r.noise_seed))
        row.update({m: 1.5 + i for m in METRIC_COLUMNS}, samples=100, wall_s=0.1)
        rows[r.key] = row
    return rows


def _fail(*_a, **_k):
    raise AssertionError("runs.csv rebuilt although nothing changed")


def test_an_unchanged_runs_csv_is_neither_built_nor_written(tmp_path, runs, monkeypatch):
    path, rows = tmp_path / "runs.csv", _rows(runs)
    frame = records.write_runs_csv(path, runs, rows)
    assert frame is not None and len(frame) == len(runs)
    text, mtime = path.read_bytes(), path.stat().st_mtime_ns
    with monkeypatch.context() as m:
        m.setattr(records, "build_frame", _fail)
        assert records.write_runs_csv(path, runs, rows) is None
    assert path.read_bytes() == text and path.stat().st_mtime_ns == mtime
    # the stamp's file equals what the frame writes
    other = tmp_path / "other.csv"
    records.write_frame(records.build_frame(runs, rows), other)
    assert other.read_bytes() == text


def test_a_changed_record_order_or_file_rebuilds(tmp_path, runs):
    path, rows = tmp_path / "runs.csv", _rows(runs)
    records.write_runs_csv(path, runs, rows)
    rows[runs[1].key]["rmse_nm"] = 99.0
    assert records.write_runs_csv(path, runs, rows) is not None
    assert ",99," in path.read_text()
    assert records.write_runs_csv(path, runs[::-1], rows) is not None  # matrix order
    path.write_text(path.read_text().replace("ok", "OK", 1))  # edited by hand
    assert records.write_runs_csv(path, runs[::-1], rows) is not None
    assert "OK" not in path.read_text()


def test_rows_with_numpy_scalars_get_no_stamp(tmp_path, runs):
    """Their record rereads as floats, which a frame may format otherwise: rebuild then."""
    path, rows = tmp_path / "runs.csv", _rows(runs)
    rows[runs[0].key]["samples"] = np.int64(100)
    records.write_runs_csv(path, runs, rows)
    assert not (tmp_path / ".runs.csv.stamp.json").exists()
    assert records.write_runs_csv(path, runs, rows) is not None


def test_versions_are_the_modules_versions():
    got = experiment.versions()
    for lib in ("numpy", "scipy", "numba", "pandas", "pydantic"):
        assert got[lib] == importlib.import_module(lib).__version__


def test_a_recorded_runs_design_is_not_checked_again(tmp_path, monkeypatch):
    cfg = tmp_path / "stamp.yaml"
    cfg.write_text(
        "name: stamp\nduration_s: 0.01\ncontrollers: [pi_sfc, dfmrac]\n"
        "reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 5.0}\n"
    )
    checked = []
    real = importlib.import_module("npmdm_cli.study.design_check").check_design

    def spy(scenario):  # the check itself (it may skip the solve: study/design_check.py)
        checked.append(scenario)
        return real(scenario)

    monkeypatch.setattr("npmdm_cli.study.design_check.check_design", spy)
    _, _, runs_, _ = experiment.build_runs(cfg, None, records_dir=tmp_path / "runs")
    assert len(checked) == 1  # one design for both controllers
    (tmp_path / "runs").mkdir()
    for r in runs_:
        (tmp_path / "runs" / f"{r.key}.json").write_text("{}")
    checked.clear()
    experiment.build_runs(cfg, None, records_dir=tmp_path / "runs")
    assert checked == []
    experiment.build_runs(cfg, None)  # without records_dir: always checked
    assert len(checked) == 1
