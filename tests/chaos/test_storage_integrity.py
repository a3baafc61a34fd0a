"""Chaos cases for storage failures and the integrity of what is reused.

Each case runs the real command in a process of its own (``chaos_helpers``) and asserts
its exit code, its wall time and peak memory, that every finished record survives, and
that it never ends in exit 3 (an internal error). Full and read-only file systems are small
tmpfs mounts, made where the tests run as root (CI does) and skipped with the reason
elsewhere. Hand-edited or hostile records, records failed on I/O and truncated traces are
recomputed rather than reused, and a hand-edited runs.csv is refused; the finished
experiment the cases damage (``finished``) is in ``conftest.py``.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from chaos_helpers import records  # tests/chaos/chaos_helpers.py
from hostile_helpers import npmdm, one_line  # tests/chaos/hostile_helpers.py

from npmdm_cli.study.records import record_digest
from npmdm_cli.util.npz import load_npz


def no_temporaries(folder: Path) -> None:
    left = [p for p in folder.rglob("*") if p.name.endswith((".tmp", ".tmp.npz"))]
    assert not left, left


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
