"""Records: atomic writes with the umask's mode, verification before reuse, runs.csv."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.study import records as R
from npmdm_cli.study.matrix import expand

CFG = {
    "name": "rec",
    "duration_s": 0.01,
    "controllers": ["pi_sfc", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
}


@pytest.fixture(scope="module")
def runs():
    return expand(CFG, "rec.yaml")


def good_record(run_) -> dict:
    rec = {
        "run_key": run_.key,
        "controller": run_.controller,
        "preset": run_.ctrl.preset,
        "scenario_hash": R.scenario_hash(run_),
        "status": "ok",
        "reason": "",
        "noise_seed": str(run_.noise_seed),
    }
    rec.update({m: 1.0 for m in METRIC_COLUMNS})
    return rec


def test_atomic_write_uses_the_umask_mode(tmp_path: Path) -> None:
    old = os.umask(0o022)
    R.file_mode.cache_clear()
    try:
        R.atomic_write_text(tmp_path / "a.txt", "x")
    finally:
        os.umask(old)
        R.file_mode.cache_clear()
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]  # no temporary left


def test_a_good_record_verifies(tmp_path: Path, runs) -> None:
    r = runs[0]
    R.write_record(tmp_path, r.key, good_record(r))
    rec, problem = R.verify_record(R.record_path(tmp_path, r.key), r, R.scenario_hash(r))
    assert problem is None and rec["run_key"] == r.key


def test_a_missing_record_is_not_a_problem(tmp_path: Path, runs) -> None:
    r = runs[0]
    assert R.verify_record(tmp_path / "none.json", r, R.scenario_hash(r)) == (None, None)


TAMPERED = {
    "status-only": '{"status": "ok"}',
    "list": "[]",
    "empty": "{}",
    "string": '"x"',
    "number": "42",
    "truncated": None,  # the good record cut in half
    "other-run": None,  # the other run's record copied over
    "wrong-hash": None,
    "metric-as-string": None,
    "failed-without-reason": None,
    "bad-status": None,
    "binary": None,
}


def tamper(kind: str, r, other) -> str:
    rec = good_record(r)
    if TAMPERED[kind] is not None:
        return TAMPERED[kind]
    if kind == "truncated":
        text = json.dumps(rec)
        return text[: len(text) // 2]
    if kind == "other-run":
        return json.dumps(good_record(other))
    if kind == "wrong-hash":
        rec["scenario_hash"] = "0" * 64
    elif kind == "metric-as-string":
        rec[METRIC_COLUMNS[0]] = "1.0"
    elif kind == "failed-without-reason":
        rec["status"] = "failed"
    elif kind == "bad-status":
        rec["status"] = "fine"
    elif kind == "binary":
        return "\udcff"
    return json.dumps(rec)


@pytest.mark.parametrize("kind", list(TAMPERED))
def test_a_tampered_record_is_rejected_with_a_reason(tmp_path: Path, runs, kind) -> None:
    r, other = runs
    path = R.record_path(tmp_path, r.key)
    path.write_bytes(tamper(kind, r, other).encode("utf-8", "surrogateescape"))
    rec, problem = R.verify_record(path, r, R.scenario_hash(r))
    assert rec is None
    assert problem and "\n" not in problem


def test_scenario_hash_ignores_the_name_but_not_the_numbers(runs) -> None:
    renamed = expand({**CFG, "name": "other", "description": "d"}, "x.yaml")
    assert R.scenario_hash(renamed[0]) == R.scenario_hash(runs[0])
    changed = expand({**CFG, "duration_s": 0.02}, "x.yaml")
    assert R.scenario_hash(changed[0]) != R.scenario_hash(runs[0])
    assert R.scenario_hash(runs[0]) != R.scenario_hash(runs[1])  # the controller counts


def test_build_frame_lists_a_repeated_key_once(runs) -> None:
    rows = {r.key: good_record(r) for r in runs}
    frame = R.build_frame([runs[0], runs[1], runs[0]], rows)
    assert frame["run_key"].tolist() == [runs[0].key, runs[1].key]
    assert "scenario_hash" not in frame.columns  # record-only: runs.csv is unchanged


def test_check_out_dir_below_a_file(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("")
    with pytest.raises(R.OutputDirError, match="a parent is a file"):
        R.check_out_dir(tmp_path / "f" / "out")
    with pytest.raises(R.OutputDirError, match="in the way"):
        R.check_out_dir(tmp_path / "f")


def test_check_out_dir_not_writable(tmp_path: Path, monkeypatch) -> None:
    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(R.tempfile, "mkstemp", denied)
    with pytest.raises(R.OutputDirError, match="not writable"):
        R.check_out_dir(tmp_path / "out")
