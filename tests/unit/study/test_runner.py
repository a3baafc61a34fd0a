"""The runner's orchestration: reuse of verified records only, one warning per rejected
record, duplicate keys computed once, workers capped, signals deferred to a flag."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import pytest

from npmdm_cli.study import runner
from npmdm_cli.study.executors import base as X
from npmdm_cli.study.executors.local import cost_chunks
from npmdm_cli.study.matrix import expand

CFG = {
    "name": "orch",
    "duration_s": 0.01,
    "controllers": ["pi_sfc", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    "sweep": {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
}


@pytest.fixture(scope="module")
def runs():
    return expand(CFG, "orch.yaml")


def test_rerun_reuses_verified_records_and_recomputes_a_tampered_one(tmp_path, runs) -> None:
    frame, computed = runner.run_matrix(runs, tmp_path)
    assert computed == len(runs)
    bad = tmp_path / "runs" / f"{runs[2].key}.json"
    bad.write_text(json.dumps({"status": "ok"}))
    warnings: list[str] = []
    rows, todo = runner.reusable(runs, tmp_path, False, warn=warnings.append)
    assert [r.key for r in todo] == [runs[2].key]
    assert len(warnings) == 1 and str(bad) in warnings[0]
    again, computed = runner.run_matrix(runs, tmp_path)
    assert computed == 1
    assert again.equals(frame)


def test_a_duplicate_key_is_computed_once_and_listed_once(tmp_path, runs) -> None:
    frame, computed = runner.run_matrix([runs[0], runs[0], runs[1]], tmp_path)
    assert computed == 2
    assert frame["run_key"].tolist() == [runs[0].key, runs[1].key]


def test_worker_count_is_capped(monkeypatch) -> None:
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: {0, 1, 2, 3})
    assert X.worker_count(100, 6) == 4
    assert X.worker_count(100, 3) == 3
    assert X.worker_count(2, 6) == 2
    assert X.worker_count(1, 0) == 1


def test_signals_only_set_the_flag_inside_a_sweep() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with X.deferred_signals() as stop:
        os.kill(os.getpid(), signal.SIGTERM)
        os.kill(os.getpid(), signal.SIGINT)
        assert stop.signum == signal.SIGTERM  # the first one counts
        with pytest.raises(X.Interrupted) as info:
            stop.check()
    assert info.value.signum == signal.SIGTERM
    assert isinstance(info.value, KeyboardInterrupt)
    assert signal.getsignal(signal.SIGTERM) == before


def test_serial_stops_after_the_run_in_flight_and_records_it(tmp_path, runs, monkeypatch):
    from npmdm_cli.study import rows as rows_mod
    from npmdm_cli.study.executors import local

    real = rows_mod.execute

    def execute_then_signal(run_, trace_dir=None):
        row = real(run_, trace_dir)
        os.kill(os.getpid(), signal.SIGINT)  # arrives while the first run is in flight
        return row

    monkeypatch.setattr(local, "execute", execute_then_signal)
    with pytest.raises(X.Interrupted):
        runner.run_matrix(runs, tmp_path)
    assert [p.stem for p in (tmp_path / "runs").glob("*.json")] == [runs[0].key]


def test_cost_chunks_are_short_first_and_of_one_dob_kind(runs) -> None:
    long = expand({**CFG, "duration_s": 0.05, "dob": {"kind": "classical"}}, "l.yaml")
    chunks = cost_chunks(long + runs, 2)
    assert all(len(c) <= 2 for c in chunks)
    assert sorted(r.key for c in chunks for r in c) == sorted(r.key for r in long + runs)
    for c in chunks:
        assert len({str(r.scenario.dob.kind) for r in c}) == 1


def test_unreachable_scheduler_is_a_scheduler_error_within_the_timeout(tmp_path, runs):
    pytest.importorskip("distributed")
    import time

    t0 = time.monotonic()
    with pytest.raises(X.SchedulerError, match="cannot connect"):
        runner.run_matrix(runs, tmp_path, scheduler="tcp://127.0.0.1:9")
    assert time.monotonic() - t0 < X.CONNECT_TIMEOUT_S + 5


def test_malformed_scheduler_is_a_scheduler_error(tmp_path, runs) -> None:
    pytest.importorskip("distributed")
    with pytest.raises(X.SchedulerError):
        runner.run_matrix(runs, tmp_path, scheduler="no port here")


def test_missing_dask_gives_the_install_hint(tmp_path, runs, monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(X.SchedulerError, match=r"pip install 'npmdm\[dask\]'"):
        runner.run_matrix(runs, tmp_path, scheduler="local")


def test_records_are_not_left_half_written(tmp_path: Path, runs) -> None:
    runner.run_matrix(runs, tmp_path)
    assert not [p for p in (tmp_path / "runs").iterdir() if p.name.startswith(".")]


def _rows_and_traces(out: Path) -> tuple[dict, dict]:
    import numpy as np

    from npmdm_cli.study.records import VOLATILE

    rows = {}
    for p in (out / "runs").glob("*.json"):
        rows[p.stem] = {k: v for k, v in json.loads(p.read_text()).items() if k not in VOLATILE}
    traces = {}
    for p in (out / "traces").glob("*.npz"):
        with np.load(p) as z:
            traces[p.stem] = {k: z[k].tobytes() for k in z.files}
    return rows, traces


def test_traced_runs_on_threads_equal_serial_and_processes(tmp_path, runs) -> None:
    """Runs that keep traces run on Python threads around the GIL-free kernel: the same
    records and trace files as one after the other, and as the process pool."""
    want = _rows_and_traces_of(tmp_path / "serial", runs, jobs=1)
    assert want[0] and len(want[1]) == len(runs)
    assert _rows_and_traces_of(tmp_path / "threads", runs, jobs=2) == want
    got = _rows_and_traces_of(tmp_path / "processes", runs, jobs=2, executor="processes")
    assert got == want


def _rows_and_traces_of(out: Path, runs, jobs: int, executor: str = "threads"):
    runner.run_matrix(runs, out, jobs=jobs, save_traces=True, executor=executor)
    return _rows_and_traces(out)


def test_traced_threads_stop_after_the_runs_in_flight_and_record_them(tmp_path, monkeypatch):
    from npmdm_cli.study import rows as rows_mod
    from npmdm_cli.study.executors import local

    many = expand(
        {**CFG, "sweep": {"product": {"reference.amplitude_m": [i * 1e-7 for i in range(1, 9)]}}},
        "many.yaml",
    )
    real = rows_mod.execute

    def execute_then_signal(run_, trace_dir=None):
        row = real(run_, trace_dir)
        os.kill(os.getpid(), signal.SIGINT)  # the main thread's handler sets the flag
        return row

    monkeypatch.setattr(local, "execute", execute_then_signal)
    with pytest.raises(X.Interrupted):
        runner.run_matrix(many, tmp_path, jobs=2, save_traces=True)
    done = {p.stem for p in (tmp_path / "runs").glob("*.json")}
    assert 1 <= len(done) < len(many)  # the runs not started were cancelled
    for key in done:  # every recorded run has its trace file
        assert (tmp_path / "traces" / f"{key}.npz").exists()


def test_a_dask_worker_takes_the_matrix_plan_before_it_runs(runs, monkeypatch) -> None:
    """A worker process does not share the client's plan: the task carries the law codes,
    so a worker given a robust law's runs and a thesis law's compiles one loop."""
    from npmdm_cli.control.laws import integral, sigma
    from npmdm_cli.engine import plan
    from npmdm_cli.study.executors import dask_cluster

    monkeypatch.setattr(plan, "_EXPECTED", [False])
    seen: list[bool] = []
    monkeypatch.setattr(
        dask_cluster,
        "execute",
        lambda r, trace_dir=None: seen.append(plan.robust_loop(integral.CODE)) or {},
    )
    dask_cluster.execute_expecting(runs[0], None, (integral.CODE,))
    assert seen == [False]
    dask_cluster.execute_expecting(runs[0], None, (integral.CODE, sigma.CODE))
    assert seen == [False, True]
