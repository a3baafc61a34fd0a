"""Determinism and resumption of ``npmdm run``: the same config gives byte-identical
results (twice, with ``--jobs 1`` and ``2``, in any sweep order), noise seeds are shared
unless the noise changes, and a rerun computes only the missing or unreadable runs
(``--force`` all of them) and writes the same runs.csv.

The shared sweep run (``sweep_run``) is in ``conftest.py``, the configs in ``cli_helpers.py``.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from cli_helpers import (  # tests/integration/cli_helpers.py
    AMPLITUDES,
    SWEEP_KEY,
    read_manifest,
    read_runs,
    run_ok,
    sweep_config,
    write_config,
)

# --------------------------------------------------------------------------------------
# determinism
# --------------------------------------------------------------------------------------


def test_same_config_twice_is_byte_identical(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    again = tmp_path / "again"
    run_ok(cfg_path, again)
    assert (again / "runs.csv").read_bytes() == (out / "runs.csv").read_bytes()
    assert read_manifest(again)["config_hash"] == read_manifest(out)["config_hash"]


def test_jobs_1_and_2_are_identical(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    par = tmp_path / "par"
    run_ok(cfg_path, par, "--jobs", "2")
    assert (par / "runs.csv").read_bytes() == (out / "runs.csv").read_bytes()
    assert read_manifest(par)["jobs"] == 2


def test_run_keys_do_not_depend_on_sweep_order(sweep_run, tmp_path: Path) -> None:
    _, out, _ = sweep_run
    rev_path = write_config(tmp_path / "rev.yaml", sweep_config(AMPLITUDES[::-1]))
    rev = tmp_path / "rev"
    run_ok(rev_path, rev)
    fwd_rows, rev_rows = read_runs(out), read_runs(rev)
    assert set(fwd_rows["run_key"]) == set(rev_rows["run_key"])
    assert rev_rows[SWEEP_KEY].tolist()[0] == AMPLITUDES[-1]  # matrix order follows the file
    a = fwd_rows.set_index("run_key").sort_index()
    b = rev_rows.set_index("run_key").sort_index()
    pd.testing.assert_frame_equal(a, b)


def test_noise_seed_shared_unless_the_noise_changes(sweep_run, tmp_path: Path) -> None:
    """Common random numbers: the seed derives from the sensor and the sample time only, so
    every controller and every amplitude of the sweep sees the same noise; changing the
    noise level gives another seed."""
    cfg_path, out, _ = sweep_run
    frame = read_runs(out)
    assert frame["noise_seed"].nunique() == 1
    other = tmp_path / "noisier"
    run_ok(cfg_path, other, "--set", "sensor.noise_std_m=2e-9")
    assert set(read_runs(other)["noise_seed"]).isdisjoint(set(frame["noise_seed"]))


def test_base_seed_changes_noise_seed(sweep_run, tmp_path: Path) -> None:
    cfg_path, out, _ = sweep_run
    other = tmp_path / "seed1"
    run_ok(cfg_path, other, "--set", "seed=1")
    a, b = read_runs(out), read_runs(other)
    assert set(a["noise_seed"]).isdisjoint(set(b["noise_seed"]))
    assert set(a["run_key"]).isdisjoint(set(b["run_key"]))


# --------------------------------------------------------------------------------------
# resume and --force
# --------------------------------------------------------------------------------------


def test_resume_computes_only_missing_runs(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    original = (out / "runs.csv").read_bytes()
    records = sorted((out / "runs").glob("*.json"))
    assert len(records) == 4
    records[1].unlink()

    result = run_ok(cfg_path, out)
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (1, 3)
    assert "1 computed, 3 reused" in result.stdout
    assert (out / "runs.csv").read_bytes() == original
    assert records[1].exists()

    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 0
    assert (out / "runs.csv").read_bytes() == original

    run_ok(cfg_path, out, "--force")
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (4, 0)
    assert (out / "runs.csv").read_bytes() == original


def test_resume_recomputes_unreadable_record(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    original = (out / "runs.csv").read_bytes()
    next(iter(sorted((out / "runs").glob("*.json")))).write_text('{"run_key": "trunc')
    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 1
    assert (out / "runs.csv").read_bytes() == original


def test_runs_csv_holds_only_the_current_matrix(sweep_run, tmp_path: Path) -> None:
    cfg_path, _, _ = sweep_run
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    # a cosmetic change keeps every key; a physical one makes new runs
    run_ok(cfg_path, out, "--set", "description=another wording")
    assert read_manifest(out)["n_computed"] == 0
    run_ok(cfg_path, out, "--set", "duration_s=0.06")
    assert read_manifest(out)["n_computed"] == 4
    frame = read_runs(out)
    assert len(frame) == 4 and (frame["samples"] == 600).all()
    assert len(list((out / "runs").glob("*.json"))) == 8  # old records are kept
