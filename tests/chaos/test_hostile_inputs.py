"""Chaos cases for bounded inputs: hostile npz archives and CSV logs, calibrations where
nothing runs or whose optimiser options are out of range, and sweeps over the limit.

Each is refused in one line (exit 2) that names the file, in bounded time and memory and
never with exit 3 (``hostile_helpers.npmdm``); ``load_npz`` itself is checked in process.
"""

from __future__ import annotations

import json
import os
import re
import resource
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hostile_helpers import CONFIG, npmdm, one_line  # tests/chaos/hostile_helpers.py

from npmdm_cli.util.npz import MAX_RATIO, RATIO_FLOOR_BYTES, NpzError, load_npz

# --- hostile npz files ---------------------------------------------------------------------


def _npy(array: np.ndarray) -> bytes:
    import io

    buf = io.BytesIO()
    np.lib.format.write_array(buf, array, allow_pickle=True)
    return buf.getvalue()


def _write_npz(path: Path, members: dict[str, bytes], deflate: bool = False) -> Path:
    mode = zipfile.ZIP_DEFLATED if deflate else zipfile.ZIP_STORED
    with zipfile.ZipFile(path, "w", mode) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _header_claiming(n: int) -> bytes:
    """A .npy member whose header says ``n`` doubles and that holds one."""
    import io

    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<f8", "fortran_order": False, "shape": (n,)}
    )
    return buf.getvalue() + b"\0" * 8


def _bytes(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def _truncated(path: Path) -> Path:
    whole = _write_npz(path, {"t.npy": _npy(np.arange(10_000.0))}).read_bytes()
    return _bytes(path, whole[:5000])


def _made(path: Path, make) -> Path:
    make(path)
    return path


HOSTILE_NPZ = {
    "not-a-zip": lambda p: _bytes(p, b"PK\x03\x04 no zip at all" * 10),
    "csv-text": lambda p: _bytes(p, b"t,y\n0,1\n"),
    "empty": lambda p: _bytes(p, b""),
    "truncated": _truncated,
    "forged-shape": lambda p: _write_npz(p, {"t.npy": _header_claiming(10**9)}),
    "pickle": lambda p: _write_npz(p, {"t.npy": _npy(np.array([{"a": 1}], dtype=object))}),
    "zip-bomb": lambda p: _write_npz(
        p, {"t.npy": _npy(np.zeros((RATIO_FLOOR_BYTES * 2) // 8))}, deflate=True
    ),
    "not-npy": lambda p: _write_npz(p, {"t.txt": b"hello"}),
    "folder": lambda p: _made(p, Path.mkdir),
    "fifo": lambda p: _made(p, os.mkfifo),
}


@pytest.mark.parametrize("kind", sorted(HOSTILE_NPZ))
def test_load_npz_refuses_hostile_archives_in_one_line(tmp_path, kind):
    path = HOSTILE_NPZ[kind](tmp_path / "x.npz")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.monotonic()
    with pytest.raises(NpzError) as exc:
        load_npz(path)
    assert time.monotonic() - t0 < 5
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200 * 1024  # KiB
    assert "\n" not in str(exc.value) and str(path) in str(exc.value)


@pytest.mark.parametrize(
    "kind",
    ["not-a-zip", "csv-text", "empty", "truncated", "forged-shape", "pickle", "zip-bomb", "fifo"],
)
def test_export_trace_of_a_hostile_npz_is_exit_2(tmp_path, kind):
    path = HOSTILE_NPZ[kind](tmp_path / "x.npz")
    res = npmdm("export-trace", str(path), "--out", str(tmp_path / "x.csv"))
    assert res.returncode == 2
    assert str(path) in one_line(res.stderr)
    assert not (tmp_path / "x.csv").exists()


def test_the_zip_bomb_ratio_is_far_from_real_traces(finished):
    for trace in (finished / "done" / "traces").glob("*.npz"):
        with zipfile.ZipFile(trace) as zf:
            assert all(i.file_size <= MAX_RATIO * max(1, i.compress_size) for i in zf.infolist())


# --- hostile CSV logs ----------------------------------------------------------------------


def _log(path: Path, t: np.ndarray) -> Path:
    np.savetxt(path, np.c_[t, np.zeros_like(t), np.zeros_like(t)], delimiter=",",
               header="t,r,y", comments="")  # fmt: skip
    return path


@pytest.mark.parametrize("kind", ["huge", "fifo", "folder", "gap", "tiny-step"])
def test_a_hostile_log_is_refused_in_one_line(tmp_path, kind):
    path = tmp_path / "log.csv"
    args = []
    if kind == "huge":  # sparse: over the size cap, in no space
        with path.open("wb") as fh:
            fh.truncate(600 << 20)
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "gap":  # --resample across a gap of 10^6 median steps
        _log(path, np.r_[np.arange(100) * 1e-4, 100.0, 100.0001, 100.0002])
        args = ["--resample"]
    else:  # --resample at a median step of 10^-12 s over 2 s
        _log(path, np.r_[np.arange(100) * 1e-12, 1.0, 2.0])
        args = ["--resample"]
    res = npmdm("metrics", str(path), "--out", str(tmp_path / "m"), *args)
    assert res.returncode == 2
    assert str(path) in one_line(res.stderr)


# --- calibration and sweep outcomes --------------------------------------------------------

CALIBRATION = """name: allfail
protocol: thesis_simulation
parameters:
  design.r_lqr: {bounds: [1.0e-300, 1.0e-299], scale: log, initial: 1.0e-300}
experiments:
  - {config: table02_sine_sim, tables: [2], controllers: [old_mrac]}
optimiser: {method: least_squares, starts: 1, max_evaluations: 2, seed: SEED}
identifiability: {jacobian: false, profile_points: 0}
"""


def test_calibration_where_every_point_fails_is_exit_2_without_overlay(tmp_path):
    (tmp_path / "c.yaml").write_text(CALIBRATION.replace("SEED", "0"))
    res = npmdm("calibrate", str(tmp_path / "c.yaml"), "--results", str(tmp_path / "r"),
                "--no-holdout")  # fmt: skip
    assert res.returncode == 2  # bounds where nothing runs: the config's error
    line = one_line(res.stderr)
    assert "every one of the 2 evaluated point(s) failed" in line and "no overlay" in line
    assert not list((tmp_path / "r").rglob("*.yaml"))
    assert (
        json.loads((tmp_path / "r" / "allfail" / "calibration.json").read_text())["status"]
        == "failed"
    )


@pytest.mark.parametrize("option", ["seed: 4294967296", "starts: 100000000", "popsize: 10000"])
def test_calibration_optimiser_options_are_validated(tmp_path, option):
    key = option.split(":")[0]
    text = CALIBRATION.replace("SEED", "0")
    if key in ("seed", "starts"):
        text = re.sub(rf"{key}: \d+", option, text)
    else:
        text = text.replace("seed: 0}", f"seed: 0, {option}}}")
    (tmp_path / "c.yaml").write_text(text)
    res = npmdm("calibrate", str(tmp_path / "c.yaml"), "--results", str(tmp_path / "r"))
    assert res.returncode == 2
    assert f"optimiser.{key}" in one_line(res.stderr)


def test_a_sweep_over_the_limit_is_refused_at_once(tmp_path):
    from npmdm_cli.config.limits import MAX_SWEEP_RUNS

    values = ", ".join(str(1e-9 * (i + 1)) for i in range(MAX_SWEEP_RUNS // 4 + 1))
    (tmp_path / "s.yaml").write_text(
        CONFIG.replace("[5.0e-8, 1.0e-7]", f"[{values}]").replace(
            "controllers: [pi_sfc, new_mrac]", "controllers: [pi_sfc, new_mrac, dfmrac, e_mrac]"
        )
    )
    t0 = time.monotonic()
    res = npmdm("validate", str(tmp_path / "s.yaml"))
    assert res.returncode == 2
    assert f"the limit is {MAX_SWEEP_RUNS:,}" in one_line(res.stderr)
    assert time.monotonic() - t0 < 30
