"""Chaos cases for storage failures, bounded inputs and the integrity of what is reused.

Each case runs the real command in a process of its own (``chaos_helpers``) and asserts
its exit code, its wall time and peak memory, that every finished record survives, and
that it never ends in exit 3 (an internal error). Full and read-only file systems are small tmpfs mounts, made
where the tests run as root (CI does) and skipped with the reason elsewhere.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import resource
import shutil
import subprocess
import time
import zipfile
from pathlib import Path

import chaos_helpers  # tests/chaos/chaos_helpers.py
import numpy as np
import pytest
from chaos_helpers import records

from npmdm_cli.study.records import record_digest
from npmdm_cli.util.npz import MAX_RATIO, RATIO_FLOOR_BYTES, NpzError, load_npz

#: Wall-time bound of one command [s]; generous for a loaded 2-core CI machine.
TIME_S = 120

CONFIG = """name: chaos
duration_s: 0.05
controllers: [pi_sfc, new_mrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 1.0}
sweep:
  product: {reference.amplitude_m: [5.0e-8, 1.0e-7]}
"""


def npmdm(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``npmdm ARGS``; assert it ends in time, in memory, and not with 3."""
    o = chaos_helpers.npmdm(*args, cwd=cwd or Path.cwd(), timeout=TIME_S)
    assert o.code != 3, o.stderr
    assert o.wall_s < TIME_S
    assert o.maxrss_kib * 1024 < chaos_helpers.MEMORY_BOUND, f"{o.maxrss_kib / 1024:.0f} MiB"
    return subprocess.CompletedProcess(list(args), o.code, o.stdout, o.stderr)


PROGRESS = re.compile(r"^[\w.-]+: (evaluation \d|\d+/\d+ runs|defaults:)")


def one_line(err: str) -> str:
    """The one error line of a refusal (warnings and progress lines aside)."""
    lines = [x for x in err.splitlines() if x and "warning:" not in x and not PROGRESS.match(x)]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def no_temporaries(folder: Path) -> None:
    left = [p for p in folder.rglob("*") if p.name.endswith((".tmp", ".tmp.npz"))]
    assert not left, left


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished experiment with traces: 4 records, 4 traces, runs.csv."""
    root = tmp_path_factory.mktemp("chaos")
    (root / "chaos.yaml").write_text(CONFIG)
    res = npmdm("-q", "run", str(root / "chaos.yaml"), "--out", str(root / "done"),
                "--save-traces")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert len(records(root / "done")) == 4
    return root


@pytest.fixture
def copy(finished, tmp_path) -> Path:
    """A fresh copy of the finished experiment (and its config) to damage."""
    shutil.copy(finished / "chaos.yaml", tmp_path / "chaos.yaml")
    shutil.copytree(finished / "done", tmp_path / "done")
    return tmp_path


def _can_mount() -> str | None:
    if os.geteuid() != 0:
        return "tmpfs mounts need root (CI runs as root)"
    if shutil.which("mount") is None:
        return "no mount command"
    return None


@contextlib.contextmanager
def tmpfs(where: Path, size: str):
    """A tmpfs of ``size`` at ``where`` (unmounted afterwards)."""
    why = _can_mount()
    if why:
        pytest.skip(why)
    where.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)],
                          capture_output=True, text=True)  # fmt: skip
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {done.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


def remount(where: Path, option: str) -> None:
    subprocess.run(["mount", "-o", f"remount,{option}", str(where)], check=True)


def fill(where: Path) -> None:
    """Fill the file system of ``where`` to the last byte."""
    with contextlib.suppress(OSError), (where / "filler").open("wb") as fh:
        while True:
            fh.write(b"\0" * (1 << 16))
            fh.flush()


# --- full and read-only file systems ------------------------------------------------------


def test_run_on_a_disk_that_fills_keeps_finished_records(copy):
    traces = sorted((copy / "done" / "traces").glob("*.npz"))
    room = sum(t.stat().st_size for t in traces[:2]) + 64 * 1024  # 2 traces and records
    with tmpfs(copy / "disk", f"{room // 1024}k") as disk:
        res = npmdm("-q", "run", str(copy / "chaos.yaml"), "--out", str(disk / "o"),
                    "--save-traces")  # fmt: skip
        line = one_line(res.stderr)
        assert res.returncode in (1, 2)
        assert "No space left on device (ENOSPC)" in line and str(disk / "o") in line
        kept = records(disk / "o")
        assert all(r["status"] == "ok" for r in kept.values())  # never a `failed` record
        assert (res.returncode == 1) == bool(kept)
        no_temporaries(disk)
        shutil.rmtree(disk / "o" / "traces")  # room again: the rerun reuses every record
        again = npmdm("run", str(copy / "chaos.yaml"), "--out", str(disk / "o"))
        assert again.returncode == 0, again.stderr
        assert f"{len(kept)} reused" in again.stdout


def test_run_into_a_read_only_folder_is_one_line(copy):
    with tmpfs(copy / "disk", "1m") as disk:
        (disk / "o").mkdir()
        remount(disk, "ro")
        res = npmdm("-q", "run", str(copy / "chaos.yaml"), "--out", str(disk / "o"))
        assert res.returncode == 2
        assert "Read-only file system" in one_line(res.stderr)


def test_report_on_a_read_only_folder_names_the_path(copy):
    with tmpfs(copy / "disk", "4m") as disk:
        shutil.copytree(copy / "done", disk / "o")
        remount(disk, "ro")
        res = npmdm("report", str(disk / "o"))
        assert res.returncode == 2
        line = one_line(res.stderr)
        assert str(disk / "o") in line and "Read-only file system (EROFS)" in line


def test_report_on_a_full_disk_names_the_path_and_leaves_no_temporary(copy):
    with tmpfs(copy / "disk", "2m") as disk:
        shutil.copytree(copy / "done", disk / "o")
        before = records(disk / "o")
        fill(disk)
        res = npmdm("report", str(disk / "o"))
        assert res.returncode == 2
        line = one_line(res.stderr)
        assert str(disk / "o") in line and "ENOSPC" in line
        no_temporaries(disk / "o")
        assert records(disk / "o") == before


def test_metrics_into_a_read_only_folder_is_one_line(copy, tmp_path):
    log = tmp_path / "log.csv"
    t = np.arange(200) * 1e-4
    np.savetxt(log, np.c_[t, np.sin(t), np.sin(t) + 1e-9], delimiter=",", header="t,r,y",
               comments="")  # fmt: skip
    with tmpfs(copy / "disk", "1m") as disk:
        remount(disk, "ro")
        res = npmdm("metrics", str(log), "--out", str(disk / "m"))
        assert res.returncode == 2
        assert "Read-only file system" in one_line(res.stderr)


# --- hostile record files ------------------------------------------------------------------


def _rerun(copy: Path, *extra: str) -> subprocess.CompletedProcess:
    return npmdm("run", str(copy / "chaos.yaml"), "--out", str(copy / "done"), *extra)


def test_a_hand_edited_metric_is_recomputed_with_one_warning(copy):
    path = sorted((copy / "done" / "runs").glob("*.json"))[0]
    rec = json.loads(path.read_text())
    true_rmse = rec["rmse_nm"]
    rec["rmse_nm"] = true_rmse / 2
    path.write_text(json.dumps(rec))
    res = _rerun(copy)
    assert res.returncode == 0, res.stderr
    warnings = [x for x in res.stderr.splitlines() if "warning" in x]
    assert len(warnings) == 1, (res.stdout, res.stderr)
    assert path.name in warnings[0] and "digest" in warnings[0]
    assert records(copy / "done")[path.stem]["rmse_nm"] == true_rmse
    assert "3 reused" in res.stdout


@pytest.mark.parametrize("kind", ["fifo", "folder", "huge", "binary", "list", "no-digest"])
def test_a_hostile_record_never_blocks_nor_fills_memory(copy, kind):
    path = sorted((copy / "done" / "runs").glob("*.json"))[0]
    own = json.loads(path.read_text())
    others = {k: v for k, v in records(copy / "done").items() if k != path.stem}
    path.unlink()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "huge":  # sparse: 4 GiB of zeros on disk in no space
        with path.open("wb") as fh:
            fh.truncate(4 << 30)
    elif kind == "binary":
        path.write_bytes(b"\xff\xfe\x00" * 100)
    elif kind == "list":
        path.write_text("[1, 2, 3]")
    else:
        own.pop("digest")
        path.write_text(json.dumps(own))
    res = _rerun(copy)
    if kind == "folder":  # the run is recomputed; its record cannot replace the folder
        assert res.returncode == 1
        line = one_line(res.stderr)
        assert str(path) in line and "3 finished run(s) kept" in line
    else:
        assert res.returncode == 0, res.stderr
        assert path.stem in records(copy / "done")
    assert sum("warning" in x for x in res.stderr.splitlines()) == 1
    after = records(copy / "done")
    assert all(after[k] == v for k, v in others.items())  # nothing finished is lost


def test_a_record_failed_on_io_is_recomputed(copy):
    path = sorted((copy / "done" / "runs").glob("*.json"))[0]
    rec = json.loads(path.read_text())
    rec.update(status="failed", reason="OSError: [Errno 28] No space left on device")
    rec["digest"] = record_digest(rec)
    path.write_text(json.dumps(rec))
    res = _rerun(copy)
    assert res.returncode == 0, res.stderr
    assert "failed on I/O" in res.stderr
    assert records(copy / "done")[path.stem]["status"] == "ok"


def test_a_truncated_trace_is_recomputed_before_reuse(copy):
    trace = sorted((copy / "done" / "traces").glob("*.npz"))[0]
    trace.write_bytes(trace.read_bytes()[:1000])
    res = _rerun(copy, "--save-traces")
    assert res.returncode == 0, res.stderr
    assert "truncated" in res.stderr and "3 reused" in res.stdout
    assert load_npz(trace)["t"].size > 0
    rep = npmdm("report", str(copy / "done"))
    assert rep.returncode == 0, rep.stderr


def test_report_refuses_a_hand_edited_runs_csv(copy):
    csv = copy / "done" / "runs.csv"
    lines = csv.read_text().splitlines()
    head = lines[0].split(",")
    cells = lines[2].split(",")
    cells[head.index("rmse_nm")] = "0.001"
    lines[2] = ",".join(cells)
    csv.write_text("\n".join(lines) + "\n")
    res = npmdm("report", str(copy / "done"))
    assert res.returncode == 2
    line = one_line(res.stderr)
    assert "does not match its records" in line and "line 3" in line and "rmse_nm" in line
    again = _rerun(copy)  # run rebuilds it from the records
    assert again.returncode == 0 and npmdm("report", str(copy / "done")).returncode == 0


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
