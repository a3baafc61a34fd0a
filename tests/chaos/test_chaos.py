"""Chaos: hostile inputs, a fake scheduler and signals at chosen points, on real processes.

Every case asserts the exit code, that it is never 3 and prints no traceback, a bound on
the time (5 s after a signal) and on the peak memory, and where runs finished, that their
records are kept complete. Signals are sent when the command is seen to be at its point: the fake
scheduler accepted the connection (handshaking), the first record exists (running), the
plots folder appears (reporting), calibration.json exists (calibrating).
"""

from __future__ import annotations

import json
import shutil
import signal
import time
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from chaos_helpers import (  # tests/chaos/chaos_helpers.py
    SIGNAL_BOUND_S,
    FakeScheduler,
    Outcome,
    check,
    npmdm,
    peak_kib,
    records,
    session_alive,
    signal_and_wait,
    spawn,
    started,
    tiny_config,
    wait_until,
    write_config,
)

CODE = {signal.SIGINT: 130, signal.SIGTERM: 143}
SIGNALS = pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["INT", "TERM"])


def sweep(n: int, **top) -> dict:
    amps = [1e-6 * (1 + i) for i in range(n // 2)]
    return tiny_config(sweep={"product": {"reference.amplitude_m": amps}}, **top)


@pytest.fixture(scope="module")
def done(tmp_path_factory) -> Path:
    """A finished experiment (two runs, traces kept) to report, export and race on."""
    root = tmp_path_factory.mktemp("done")
    cfg = write_config(root / "chaos.yaml", tiny_config())
    check(npmdm("run", cfg, "--out", root / "exp", "--save-traces", "-q", cwd=root), 0)
    return root / "exp"


# --- a scheduler that accepts TCP but is not Dask; signals at every stage ---------------


@pytest.mark.parametrize("answer", [False, True], ids=["silent", "web_page"])
def test_fake_scheduler_is_one_line_exit_2_in_bounded_time(tmp_path, answer) -> None:
    fake = FakeScheduler(answer)
    try:
        cfg = write_config(tmp_path / "c.yaml", tiny_config())
        o = check(npmdm("run", cfg, "--out", tmp_path / "o", "--scheduler", fake.address,
                        cwd=tmp_path, timeout=120), 2, 60)  # fmt: skip
    finally:
        fake.close()
    assert fake.accepted >= 1
    lines = o.stderr.strip().splitlines()
    assert len(lines) == 1 and fake.address in lines[0], o.stderr
    # the handshake is bounded by the 5 s connect limit, start-up aside
    assert "within 5 s" in lines[0]


@SIGNALS
def test_signal_while_handshaking(tmp_path, signum) -> None:
    fake = FakeScheduler()
    try:
        cfg = write_config(tmp_path / "c.yaml", tiny_config())
        with started("run", cfg, "--out", tmp_path / "o", "--scheduler", fake.address,
                     cwd=tmp_path) as proc:  # fmt: skip
            wait_until(proc, lambda: fake.accepted >= 1, "connected")
            time.sleep(0.3)  # inside the handshake that never completes
            o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    finally:
        fake.close()
    assert "interrupted" in o.stderr


@SIGNALS
def test_signal_while_a_local_cluster_starts(tmp_path, signum) -> None:
    """Starting a LocalCluster takes seconds; a signal then still ends the command in 5 s,
    with no worker left and every record kept complete."""
    cfg = write_config(tmp_path / "c.yaml", sweep(8))
    out = tmp_path / "o"
    with started("run", cfg, "--out", out, "--scheduler", "local", "--jobs", "2",
                 cwd=tmp_path) as proc:  # fmt: skip
        # the first process it spawns (resource tracker, nanny's worker): starting up
        wait_until(proc, lambda: len(session_alive(proc.pid)) >= 2, "starting the cluster")
        o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    assert "interrupted" in o.stderr
    records(out)  # whatever finished is complete


@SIGNALS
@pytest.mark.parametrize("jobs", ["1", "2"])
def test_signal_while_running_keeps_every_finished_run(tmp_path, signum, jobs) -> None:
    cfg = write_config(tmp_path / "c.yaml", sweep(40, duration_s=0.5))
    out = tmp_path / "o"
    with started("run", cfg, "--out", out, "--jobs", jobs, cwd=tmp_path) as proc:
        wait_until(proc, lambda: len(list((out / "runs").glob("*.json"))) >= 1, "running")
        o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    kept = records(out)  # every record parses and names its own key
    assert 1 <= len(kept) < 40 and "finished runs are kept" in o.stderr
    assert not list((out / "runs").glob("*.tmp*")), "temporary files left"


@SIGNALS
def test_signal_while_reporting_leaves_no_worker(done, tmp_path, signum) -> None:
    exp = tmp_path / "exp"
    shutil.copytree(done, exp)
    # another test may have reported `done` already: without its figures the report must
    # draw them again (else it is up to date at once and ends before the signal lands)
    for drawn in ("plots", "tables"):
        shutil.rmtree(exp / drawn, ignore_errors=True)
    for drawn in ("report.html", "report.md", ".report-stamp.json"):
        (exp / drawn).unlink(missing_ok=True)
    with started("report", tmp_path, "--jobs", "2", cwd=tmp_path) as proc:
        wait_until(proc, lambda: (exp / "plots").is_dir(), "reporting")
        o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    assert "interrupted" in o.stderr
    assert len(records(exp)) == 2  # the runs are untouched


CALIBRATION_EXPERIMENT = """\
name: tiny_noise
table: "3"
duration_s: 0.3
plant: {parameters: table10}
design: {parameters: table1}
dob: {kind: none}
sensor: {noise_std_m: 1.0e-9}
controllers: [old_mrac, new_mrac, dfmrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 0.7957747154594768}
"""

CALIBRATION = """\
name: tiny
protocol: thesis_simulation
parameters:
  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log, initial: 1.5e-9}
experiments:
  - {config: tiny_noise.yaml, tables: [3], controllers: [old_mrac, new_mrac, dfmrac]}
optimiser: {method: least_squares, starts: 1, max_evaluations: 400, fd_step: 0.01, tolerance: 1.0e-12}
identifiability: {jacobian: false, profile_points: 0}
overlay: machine/tiny.yaml
"""


@SIGNALS
def test_signal_while_calibrating_names_the_kept_point(tmp_path, signum) -> None:
    (tmp_path / "tiny_noise.yaml").write_text(CALIBRATION_EXPERIMENT)
    (tmp_path / "tiny.yaml").write_text(CALIBRATION)
    results = tmp_path / "results"
    saved = results / "tiny" / "calibration.json"
    with started("calibrate", "tiny.yaml", "--results", results, "--no-holdout",
                 cwd=tmp_path) as proc:  # fmt: skip
        wait_until(proc, saved.is_file, "calibrating")
        o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    assert "<name>" not in o.stderr and str(saved) in o.stderr, o.stderr
    assert json.loads(saved.read_text())["status"] == "interrupted"
    assert not (tmp_path / "machine" / "tiny.yaml").exists()


# --- no exit 3 for environment or user problems -------------------------------------------


def test_closed_pipe_is_quiet(tmp_path) -> None:
    # 3000 runs list ~146 kB, more than a pipe holds (64 kB): the command must still be
    # writing when the reader goes (400 runs, 19 kB, could all be written first: exit 0)
    cfg = write_config(tmp_path / "c.yaml", sweep(3000))
    with started("run", cfg, "--dry-run", cwd=tmp_path) as proc:
        t0 = time.monotonic()
        proc.stdout.readline()
        proc.stdout.close()  # what `| head -1` does
        _, err = proc.communicate(timeout=120)
    o = check(Outcome(proc.returncode, "", err, time.monotonic() - t0), 141)
    assert o.stderr == "", o.stderr


def write_log(path: Path, y_at: dict[int, float] | None = None, ts: float = 1e-4) -> Path:
    t = np.arange(20000) * ts
    r = 1e-6 * np.sin(2 * np.pi * t / (20000 * ts))
    y = r + 1e-9 * np.random.default_rng(0).standard_normal(t.size)
    u = np.sin(2 * np.pi * t / (20000 * ts))
    for i, v in (y_at or {}).items():
        y[i] = v
    pd.DataFrame({"t": t, "r": r, "y": y, "u": u}).to_csv(path, index=False)
    return path


def test_a_directory_where_a_record_should_be(tmp_path) -> None:
    cfg = write_config(tmp_path / "c.yaml", tiny_config())
    out = tmp_path / "o"
    check(npmdm("run", cfg, "--out", out, "-q", cwd=tmp_path), 0)
    victim = sorted((out / "runs").glob("*.json"))[0]
    victim.unlink()
    victim.mkdir()
    (victim / "x").write_text("")
    o = npmdm("run", cfg, "--out", out, "--force", "-q", cwd=tmp_path)
    assert o.code in (1, 2), o
    check(o, o.code)
    if o.code == 2:
        assert victim.name in o.stderr
    assert len(records(out)) == 1  # the other run is kept


def test_npz_with_a_corrupt_member_for_export_trace(done, tmp_path) -> None:
    src = sorted((done / "traces").glob("*.npz"))[0]
    bad = tmp_path / "member.npz"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(bad, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            zout.writestr(info, data[: len(data) // 3] if info.filename == "t.npy" else data)
    o = check(npmdm("export-trace", bad, "--out", tmp_path / "x.csv", cwd=tmp_path), 2)
    assert len(o.stderr.strip().splitlines()) == 1


def test_identify_friction_on_a_tiny_time_step(tmp_path) -> None:
    log = write_log(tmp_path / "tiny_dt.csv", ts=1e-12)
    o = check(npmdm("identify", "friction", log, "--out", tmp_path / "f", cwd=tmp_path), 2)
    assert len(o.stderr.strip().splitlines()) == 1 and "tiny_dt.csv" in o.stderr


def test_huge_position_is_refused_not_inf_beside_nan(tmp_path) -> None:
    log = write_log(tmp_path / "big.csv", y_at={15000: 1e308})
    o = check(npmdm("metrics", log, "--out", tmp_path / "m", cwd=tmp_path), 2)
    assert len(o.stderr.strip().splitlines()) == 1 and "1e+308" in o.stderr
    assert not (tmp_path / "m" / "runs.csv").exists()


def test_two_reports_racing_on_the_same_plots_folder(done, tmp_path) -> None:
    exp = tmp_path / "exp"
    shutil.copytree(done, exp)
    shutil.rmtree(exp / "plots", ignore_errors=True)
    procs = [spawn("report", tmp_path, "--jobs", "2", cwd=tmp_path) for _ in range(2)]
    for p in procs:
        out, err = p.communicate(timeout=600)
        check(Outcome(p.returncode, out, err, 0.0, peak_kib(p)), 0)
    assert (tmp_path / "report.html").is_file()


@SIGNALS
def test_signal_while_reproducing_kills_the_report_child(tmp_path, signum) -> None:
    results = tmp_path / "results"
    with started("reproduce", "--only", "2", "--jobs", "2", "--results", results,
                 cwd=tmp_path) as proc:  # fmt: skip
        wait_until(proc, lambda: any(results.glob("*/runs/*.json")), "running")
        o = check(signal_and_wait(proc, signum), CODE[signum], SIGNAL_BOUND_S)
    assert "interrupted" in o.stderr
    for exp in results.iterdir():
        if (exp / "runs").is_dir():
            records(exp)  # every kept record is complete


def test_two_reproduce_runs_racing_on_the_same_folder(tmp_path) -> None:
    results = tmp_path / "results"
    args = ("-q", "reproduce", "--only", "2", "--jobs", "2", "--results", results)
    procs = [spawn(*args, cwd=tmp_path) for _ in range(2)]
    for p in procs:
        out, err = p.communicate(timeout=900)
        check(Outcome(p.returncode, out, err, 0.0, peak_kib(p)), 0)
    assert (results / "report.html").is_file()
