"""Robustness of ``npmdm run``: the limits and the invariants of a run.

* a sweep too large to hold is refused at once;
* results do not depend on the executor (--jobs 1, --jobs 2, Dask) nor on the other runs
  of the matrix;
* a diverging run is a failed run, not a crash;
* the run key includes the package version, and traces kept at another decimation are
  recomputed.

Configs are tiny (0.05-0.2 s simulated).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from helpers import (  # noqa: I001  (tests/integration/helpers.py)
    amplitude_sweep,
    assert_no_traceback,
    cli,
    read_manifest,
    read_runs,
    record_files,
    run_cli,
    run_ok,
    tiny_config,
    write_config,
)

import npmdm_cli
import npmdm_cli.study.matrix as matrix_mod
from npmdm_cli.study.matrix import expand

# --------------------------------------------------------------------------------------
# a sweep too large to hold is refused, quickly
# --------------------------------------------------------------------------------------

HUGE_KEYS = ["reference.amplitude_m", "reference.frequency_hz", "sensor.noise_std_m", "seed"]


def _huge(kind: str) -> dict[str, Any]:
    lists = {
        "reference.amplitude_m": [1e-6 * (1 + i / 1000) for i in range(1000)],
        "reference.frequency_hz": [1.0 + i for i in range(1000)],
        "sensor.noise_std_m": [1e-9 * i for i in range(1000)],
        "seed": list(range(1000)),
    }
    if kind == "product":
        sweep = {"product": lists}
    else:  # three product axes times 100 zip rows, 100 values each (the file stays < 64 KiB)
        sweep = {
            "product": {k: lists[k][:100] for k in HUGE_KEYS[:3]},
            "zip": {"seed": lists["seed"][:100], "plant.k_atg": [100.0 + i for i in range(100)]},
        }
    return tiny_config(controllers=["pi_sfc"], sweep=sweep)


@pytest.mark.parametrize("kind", ["product", "zip"])
@pytest.mark.parametrize("command", ["validate", "run", "dry-run"])
def test_huge_sweep_is_refused_quickly(tmp_path: Path, kind: str, command: str) -> None:
    cfg_path = write_config(tmp_path / "huge.yaml", _huge(kind))
    out = tmp_path / "out"
    args = {
        "validate": ["validate", cfg_path],
        "run": ["run", cfg_path, "--out", out],
        "dry-run": ["run", cfg_path, "--out", out, "--dry-run"],
    }[command]
    # the bound is relative to a valid one-run validate in the same process (imports warm),
    # so a loaded machine does not fail it; refusing must not expand the 1e12-run matrix
    small = write_config(tmp_path / "small.yaml", amplitude_sweep([1e-6]))
    cli("validate", small)
    t0 = time.perf_counter()
    assert cli("validate", small).exit_code == 0
    reference = time.perf_counter() - t0
    t0 = time.perf_counter()
    result = cli(*args)
    elapsed = time.perf_counter() - t0
    assert result.exit_code == 2, result.output
    assert_no_traceback(result)
    n_runs = "1,000,000,000,000" if kind == "product" else "100,000,000"
    assert f"{n_runs} runs" in result.stderr, result.stderr
    assert f"{matrix_mod.MAX_RUNS:,}" in result.stderr
    assert all(line.startswith(str(cfg_path)) for line in result.stderr.splitlines())
    assert elapsed < 2.0 + 3 * reference, f"{elapsed:.2f} s (a valid validate: {reference:.2f} s)"
    assert not out.exists()


def test_max_runs_boundary(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.setattr(matrix_mod, "MAX_RUNS", 4)
    cfg = amplitude_sweep([1e-6, 2e-6])  # 2 scenarios x 2 controllers = 4 runs
    assert cli("validate", write_config(tmp_path / "four.yaml", cfg)).exit_code == 0
    cfg["controllers"] = ["pi_sfc", "dfmrac", "new_mrac"]
    result = cli("validate", write_config(tmp_path / "six.yaml", cfg))
    assert result.exit_code == 2
    assert "6 runs requested; the limit is 4" in result.stderr


# --------------------------------------------------------------------------------------
# determinism across executors, and independence of the other runs
# --------------------------------------------------------------------------------------

EXEC_AMPLITUDES = [1e-6, 2e-6, 3e-6]


@pytest.fixture(scope="module")
def exec_sweep(tmp_path_factory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("exec")
    cfg_path = write_config(root / "exec.yaml", amplitude_sweep(EXEC_AMPLITUDES, duration_s=0.1))
    out = root / "jobs1"
    run_ok(cfg_path, out, "--jobs", "1")
    return cfg_path, out


def test_jobs_2_matches_jobs_1(exec_sweep, tmp_path: Path) -> None:
    cfg_path, ref = exec_sweep
    run_ok(cfg_path, tmp_path / "jobs2", "--jobs", "2")
    assert (tmp_path / "jobs2" / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()


def test_dask_local_cluster_matches_jobs_1(exec_sweep, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    cfg_path, ref = exec_sweep
    out = tmp_path / "dask"
    args = ("run", cfg_path, "--out", out, "--scheduler", "local", "--jobs", "2")
    proc = run_cli(*args, cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    assert (out / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()
    man = read_manifest(out)
    assert (man["scheduler"], man["n_computed"]) == ("local", 3 * 2)
    # the records the client wrote are reused by a local rerun
    run_ok(cfg_path, out)
    assert read_manifest(out)["n_computed"] == 0
    assert (out / "runs.csv").read_bytes() == (ref / "runs.csv").read_bytes()


def test_run_does_not_depend_on_the_other_runs(exec_sweep, tmp_path: Path) -> None:
    _, ref = exec_sweep
    shared = EXEC_AMPLITUDES[1]
    one = tmp_path / "one"
    run_ok(write_config(tmp_path / "one.yaml", amplitude_sweep([shared], duration_s=0.1)), one)
    full = read_runs(ref)
    full = full[full["reference.amplitude_m"] == shared].reset_index(drop=True)
    single = read_runs(one)
    assert single["run_key"].tolist() == full["run_key"].tolist()
    pd.testing.assert_frame_equal(single, full)
    # without a sweep (the value written in the file) the key and the metrics are the same
    plain_cfg = tiny_config(duration_s=0.1)
    plain_cfg["reference"]["amplitude_m"] = shared
    plain = tmp_path / "plain"
    run_ok(write_config(tmp_path / "plain.yaml", plain_cfg), plain)
    flat = read_runs(plain)
    common = [c for c in flat.columns if c in full.columns]
    assert "reference.amplitude_m" not in flat.columns
    pd.testing.assert_frame_equal(flat[common], full[common])


# --------------------------------------------------------------------------------------
# a diverging run is reported, not fatal
# --------------------------------------------------------------------------------------

ABSURD = [1e30] * 5


@pytest.mark.parametrize("jobs", [1, 2])
def test_diverging_run_is_a_failed_run(tmp_path: Path, jobs: int) -> None:
    # a wide saturation lets the absurd adaptive gains act (the default [-0.4, 0.75] V
    # keeps even gains of 1e30 bounded: those runs end 'ok')
    cfg = tiny_config(
        duration_s=0.2,
        plant={"saturation": [-1e6, 1e6]},
        controllers=[
            "pi_sfc",
            "dfmrac",
            {"preset": "dfmrac", "name": "absurd_dfmrac", "gains": ABSURD},
            {"preset": "new_mrac", "name": "absurd_mrac", "gains": ABSURD},
        ],
    )
    cfg_path = write_config(tmp_path / "c.yaml", cfg)
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out, "--jobs", jobs)
    assert result.exit_code == 1, result.output + result.stderr
    assert_no_traceback(result)
    frame = read_runs(out).set_index("controller")
    for name in ("pi_sfc", "dfmrac"):
        assert frame.loc[name, "status"] == "ok"
        assert math.isfinite(frame.loc[name, "rmse_nm"])
    for name in ("absurd_dfmrac", "absurd_mrac"):
        assert frame.loc[name, "status"] == "failed"
        assert "diverged" in frame.loc[name, "reason"]
        assert math.isnan(frame.loc[name, "rmse_nm"])
        assert f"failed: {frame.loc[name, 'run_key']} {name}: diverged" in result.stderr
    man = read_manifest(out)
    assert (man["n_runs"], man["n_failed"]) == (4, 2)
    # the failed runs' records are kept: a rerun recomputes nothing
    again = cli("run", cfg_path, "--out", out)
    assert again.exit_code == 1
    assert read_manifest(out)["n_computed"] == 0


def test_tiny_position_bound_diverges_in_workers(tmp_path: Path) -> None:
    bound = "plant.position_bound_m"
    cfg = tiny_config(controllers=["pi_sfc"], sweep={"product": {bound: [0.1, 1e-12, 0.05]}})
    # a reference inside every bound (validate refuses one beyond it); the 1 nm noise then
    # drives |x1| past 1e-12 m at run time
    cfg["reference"]["amplitude_m"] = 1e-13
    cfg_path = write_config(tmp_path / "c.yaml", cfg)
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out, "--jobs", "2")
    assert result.exit_code == 1
    assert_no_traceback(result)
    frame = read_runs(out)
    bad = frame[bound] == 1e-12
    assert frame.loc[bad, "status"].eq("failed").all()
    assert frame.loc[bad, "reason"].str.contains("diverged").all()
    assert frame.loc[~bad, "status"].eq("ok").all()


# --------------------------------------------------------------------------------------
# the run key includes the package version
# --------------------------------------------------------------------------------------


def test_run_key_includes_the_package_version(monkeypatch, tmp_path: Path) -> None:
    cfg = amplitude_sweep([1e-6, 2e-6])
    before = expand(cfg, "c.yaml")
    assert matrix_mod.__version__ == npmdm_cli.__version__
    monkeypatch.setattr(matrix_mod, "__version__", matrix_mod.__version__ + ".post1")
    after = expand(cfg, "c.yaml")
    assert len(before) == len(after) == 4
    assert {r.key for r in before}.isdisjoint({r.key for r in after})
    # only the key changes: the scenario and its noise are the same
    assert [r.noise_seed for r in before] == [r.noise_seed for r in after]
    assert [r.swept for r in before] == [r.swept for r in after]


def test_records_of_another_version_are_not_reused(monkeypatch, tmp_path: Path) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", amplitude_sweep([1e-6, 2e-6]))
    out = tmp_path / "out"
    run_ok(cfg_path, out)
    old = read_runs(out)
    monkeypatch.setattr(matrix_mod, "__version__", "0.0.0.dev0")
    run_ok(cfg_path, out)
    man = read_manifest(out)
    assert (man["n_computed"], man["n_reused"]) == (4, 0)
    new = read_runs(out)
    assert set(old["run_key"]).isdisjoint(set(new["run_key"]))
    assert len(record_files(out)) == 8  # both versions' records are kept
    pd.testing.assert_frame_equal(old.drop(columns="run_key"), new.drop(columns="run_key"))


def test_traces_at_another_decimation_are_recomputed(tmp_path: Path) -> None:
    """A run whose traces were kept every n samples is recomputed when asked for another n."""
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config())
    out = tmp_path / "out"
    for every, computed in ((1, True), (1, False), (5, True)):
        result = cli(
            "run", cfg_path, "--out", out, "--save-traces", "--set", f"traces.every={every}"
        )
        assert result.exit_code == 0, result.output
        manifest = json.loads((out / "manifest.json").read_text())
        assert (manifest["n_computed"] > 0) is computed, (every, manifest["n_computed"])
    frame = read_runs(out)
    trace = np.load(out / "traces" / f"{frame['run_key'][0]}.npz")
    assert trace["t"][1] - trace["t"][0] == pytest.approx(5 * 1e-4)
