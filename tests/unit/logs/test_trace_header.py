"""A trace's metric window and decimation survive export-trace as CSV header lines."""

from __future__ import annotations

import numpy as np

from npmdm_cli.logs.commands import decimation_warning, recorded_settings
from npmdm_cli.logs.export import export_trace, trace_header
from npmdm_cli.study.rows import trace_settings


def _trace(path, window, every):
    t = np.arange(100) * 1e-3
    np.savez(path, t=t, r=np.sin(t), y=np.sin(t) * 0.9, **trace_settings(window, every))


def test_window_and_decimation_round_trip(tmp_path):
    _trace(tmp_path / "a.npz", (0.25, None), 10)
    out = export_trace(tmp_path / "a.npz", tmp_path / "a.csv")
    assert trace_header(out) == {"window_s": [0.25, None], "trace_every": 10}
    assert recorded_settings(out) == ((0.25, None), 10)
    _trace(tmp_path / "b.npz", (0.0, 0.05), 1)
    out = export_trace(tmp_path / "b.npz", tmp_path / "b.csv")
    assert recorded_settings(out) == ((0.0, 0.05), 1)
    assert out.read_text().splitlines()[2].startswith("t,")


def test_a_log_without_settings_keeps_the_default(tmp_path):
    log = tmp_path / "bench.csv"
    log.write_text("# bench export, 2 kHz\n# npmdm window_s: not json\nt,r,y\n0,0,0\n")
    assert trace_header(log) == {}
    assert recorded_settings(log) == (None, 1)
    np.savez(tmp_path / "old.npz", t=np.arange(5.0), r=np.zeros(5), y=np.zeros(5))
    assert trace_header(export_trace(tmp_path / "old.npz", tmp_path / "old.csv")) == {}


def test_decimation_warning():
    assert decimation_warning(1) is None
    line = decimation_warning(10)
    assert line.startswith("warning:") and "every 10th sample" in line and "\n" not in line


def test_trace_source_names_the_run_and_reads_no_fifo(tmp_path):
    import json
    import os

    from npmdm_cli.logs.export import trace_source

    run = tmp_path / "run"
    (run / "traces").mkdir(parents=True)
    _trace(run / "traces" / "abc.npz", (1.0, None), 1)
    (run / "manifest.json").write_text(json.dumps({"experiment": "sine"}))
    (run / "runs.csv").write_text("run_key,controller\nabc,dfmrac\n")
    want = {"experiment": "sine", "controller": "dfmrac", "run_key": "abc"}
    assert trace_source(run / "traces" / "abc.npz") == want
    assert trace_source(run / "traces" / "other.npz") is None  # not in runs.csv
    (run / "manifest.json").unlink()
    os.mkfifo(run / "manifest.json")
    assert trace_source(run / "traces" / "abc.npz") is None  # never blocks on a FIFO
