"""``npmdm metrics``, ``npmdm identify friction`` and ``npmdm export-trace`` end to end.

Logs come from the simulator (``npmdm run --save-traces`` + ``export-trace``) and by hand
(edge cases). Every command runs as a real subprocess: bad logs must give one line on
stderr, exit 2 and no traceback.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from npmdm_cli.analysis.metrics import error_metrics

REPO = Path(__file__).resolve().parents[2]
SHORT_IDENT = {
    "name": "ident_short",
    "duration_s": 9.0,
    "plant": {"parameters": "table10", "sign": "exact", "initial_state": [3.75e-3, 0.0],
              "position_bound_m": 0.01},
    "dob": {"kind": "none"},
    "controllers": ["pi_sfc"],
    "reference": {"kind": "velocity_segments", "v_min_m_s": 2e-4, "v_max_m_s": 2e-3,
                  "n_levels": 4, "dwell_s": 0.5, "rest_s": 0.1, "start_s": 0.3},
    "traces": {"save": True},
    # no metrics.window_s: the run's default window, min(1 s, duration / 2) to the end, is
    # the one `npmdm metrics` takes on the exported log (test_metrics_of_a_simulated_log...)
}  # fmt: skip


def npmdm(*args, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "CI": "1", "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", *map(str, args)],
        capture_output=True, text=True, cwd=cwd, env=env, timeout=900,
    )  # fmt: skip


def ok(proc) -> str:
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc.stdout


def refused(proc, *needles: str) -> None:
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr + proc.stdout
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


@pytest.fixture(scope="module")
def simulated(tmp_path_factory) -> dict[str, Path]:
    """One short identification run, its trace as CSV in m and in um."""
    root = tmp_path_factory.mktemp("sim")
    cfg = root / "ident.yaml"
    cfg.write_text(yaml.safe_dump(SHORT_IDENT))
    ok(npmdm("run", cfg, "--out", root / "run", cwd=root))
    (trace,) = (root / "run" / "traces").glob("*.npz")
    ok(npmdm("export-trace", trace, "--out", root / "log_m.csv", cwd=root))
    ok(npmdm("export-trace", trace, "--out", root / "log_um.csv", "--unit", "um", cwd=root))
    return {"root": root, "trace": trace, "m": root / "log_m.csv", "um": root / "log_um.csv"}


def test_metrics_of_a_simulated_log_equal_the_runs(simulated) -> None:
    """Same default window as run: the metrics agree, and the window is printed and kept."""
    root = simulated["root"]
    printed = ok(npmdm("metrics", simulated["m"], "--out", root / "metrics_m", cwd=root))
    ok(npmdm("metrics", simulated["um"], "--unit", "um", "--out", root / "metrics_um", cwd=root))
    assert printed.splitlines()[0].startswith(
        "metric window: t from 1 s to the end (the run's metrics.window_s, recorded in the trace"
    )
    manifest = json.loads((root / "metrics_m" / "manifest.json").read_text())
    assert manifest["resolved_config"]["metrics"]["window_s"] == [1.0, None]
    assert "not recorded" not in (root / "metrics_m" / "report.html").read_text()
    run = pd.read_csv(root / "run" / "runs.csv").iloc[0]
    for name in ("metrics_m", "metrics_um"):
        got = pd.read_csv(root / name / "runs.csv").iloc[0]
        for key in ("rmse_nm", "max_error_nm", "p95_abs_error_nm"):
            assert got[key] == pytest.approx(run[key], rel=1e-6), (name, key)
        for f in ("tables/rmse_nm.csv", "plots/errors.png", "report.html",
                  "plots/traces/all/error.png", "plots/traces/all/control.png"):  # fmt: skip
            assert (root / name / f).is_file(), f


def test_metrics_window_options_override_the_default(simulated) -> None:
    root = simulated["root"]
    whole = ok(npmdm("metrics", simulated["m"], "--start", 0, "--out", root / "whole", cwd=root))
    assert whole.splitlines()[0] == "metric window: t from 0 s to the end"
    got = pd.read_csv(root / "whole" / "runs.csv").iloc[0]
    assert got["samples"] == len(pd.read_csv(simulated["m"], comment="#"))


def test_metrics_of_an_exported_trace_take_the_runs_window(simulated) -> None:
    """The trace records the run's window and decimation; export-trace writes them as
    header lines, metrics evaluates over that window and warns of the decimation."""
    root = simulated["root"]
    cfg = root / "windowed.yaml"
    spec = {**SHORT_IDENT, "name": "windowed", "duration_s": 3.0}
    spec.update(metrics={"window_s": [0.0, None]}, traces={"save": True, "every": 10})
    cfg.write_text(yaml.safe_dump(spec))
    ok(npmdm("run", cfg, "--out", root / "windowed", cwd=root))
    (trace,) = (root / "windowed" / "traces").glob("*.npz")
    with np.load(trace) as data:
        assert float(data["window_start_s"]) == 0.0
        assert np.isnan(float(data["window_end_s"]))
        assert int(data["trace_every"]) == 10
    log = root / "windowed.csv"
    ok(npmdm("export-trace", trace, "--out", log, cwd=root))
    head = log.read_text().splitlines()[:3]
    assert head[:2] == ["# npmdm window_s: [0.0, null]", "# npmdm trace_every: 10"]
    source = {"experiment": "windowed", "controller": "pi_sfc", "run_key": trace.stem}
    assert head[2] == f"# npmdm source: {json.dumps(source)}"
    proc = npmdm("metrics", log, "--out", root / "windowed_metrics", cwd=root)
    printed = ok(proc)
    assert printed.splitlines()[0].startswith("metric window: t from 0 s to the end (the run's")
    warning = [line for line in proc.stderr.splitlines() if line.startswith("warning:")]
    assert len(warning) == 1 and "every 10th sample" in warning[0]
    manifest = json.loads((root / "windowed_metrics" / "manifest.json").read_text())
    assert manifest["experiment"] == "windowed, pi_sfc (exported trace)"  # not the run key
    got = pd.read_csv(root / "windowed_metrics" / "runs.csv").iloc[0]
    assert got["controller"] == "pi_sfc"
    assert got["samples"] == len(pd.read_csv(log, comment="#"))  # the whole trace
    run = pd.read_csv(root / "windowed" / "runs.csv").iloc[0]
    assert got["rmse_nm"] == pytest.approx(run["rmse_nm"], rel=0.05)  # decimated: close
    # --start still wins over the recorded window
    later = ok(npmdm("metrics", log, "--start", 1, "--out", root / "later", cwd=root))
    assert later.splitlines()[0] == "metric window: t from 1 s to the end"


def test_identify_a_simulated_log(simulated) -> None:
    root, out = simulated["root"], simulated["root"] / "fit"
    text = ok(npmdm("identify", "friction", simulated["um"], "--unit", "um", "--parameters",
                    "table10", "--out", out, cwd=root))  # fmt: skip
    assert "F_c = " in text and "R^2" in text
    table = pd.read_csv(out / "friction.csv").set_index("parameter")
    assert table.loc["F_s", "estimate"] == pytest.approx(5.0, rel=0.01)
    # the CSV in um through the CLI gives what the estimator gives on the trace itself
    # (4 speeds only: too few for the 5 % recovery, see tests/unit/identification)
    from npmdm_cli.identification.segments import steady_forces
    from npmdm_cli.identification.stribeck import fit_stribeck

    with np.load(simulated["trace"]) as z:
        sf = steady_forces(z["t"], z["y"], z["u"], r=z["r"], force_gain_N=9.0,
                           damping_N_s_per_m=15.0)  # fmt: skip
    want = fit_stribeck(sf.used["velocity_m_s"].to_numpy(), sf.used["force_N"].to_numpy())
    np.testing.assert_allclose(table["estimate"].to_numpy(), want.estimate, rtol=1e-5, atol=1e-9)
    overlay = yaml.safe_load((out / "overlay.yaml").read_text())
    assert set(overlay) >= {"design.friction.stribeck_velocity_m_per_s",
                            "design.friction.shape_factor", "plant.friction.coulomb_N"}  # fmt: skip
    summary = json.loads((out / "summary.json").read_text())
    assert summary["r2_folded"] > 0.9999 and (out / "friction.png").is_file()
    # the overlay is a valid set of config overrides
    sets = [a for k, v in overlay.items() for a in ("--set", f"{k}={v}")]
    ok(npmdm("validate", REPO / "configs" / "identify_friction.yaml", *sets, cwd=root))


def hand_log(path: Path, t=None, **cols) -> Path:
    t = np.arange(0.0, 0.5, 1e-3) if t is None else t
    base = {"t": t, "r": 1e-6 * np.sin(20 * t), "y": 1e-6 * np.sin(20 * t) - 2e-9 * np.cos(7 * t)}
    frame = pd.DataFrame({**base, **cols})
    frame.to_csv(path, index=False)
    return path


def test_column_mapping_and_units(tmp_path) -> None:
    t = np.arange(0.0, 0.5, 1e-3)
    r, y = 1e-6 * np.sin(20 * t), 1e-6 * np.sin(20 * t) - 2e-9 * np.cos(7 * t)
    pd.DataFrame({"time": t, "ref_um": r * 1e6, "ypos_um": y * 1e6}).to_csv(
        tmp_path / "desk.csv", sep=";", index=False
    )
    out = tmp_path / "m"
    ok(npmdm("metrics", "desk.csv", "--map", "t=time,r=ref_um", "--map", "y=ypos_um",
             "--unit", "um", "--out", out, cwd=tmp_path))  # fmt: skip
    got = pd.read_csv(out / "runs.csv").iloc[0]
    keep = t >= t[0] + min(1.0, (t[-1] - t[0]) / 2)  # run's default window: the second half
    want = error_metrics((r - y)[keep], 1e-3)
    assert got["rmse_nm"] == pytest.approx(want["rmse_nm"], rel=1e-9)
    assert got["samples"] == keep.sum()


def test_non_uniform_time_is_refused_or_resampled(tmp_path) -> None:
    t = np.sort(np.r_[np.arange(0.0, 0.5, 1e-3), 0.2505])
    hand_log(tmp_path / "jitter.csv", t=t)
    refused(npmdm("metrics", "jitter.csv", cwd=tmp_path), "jitter.csv", "non-uniform",
            "--resample")  # fmt: skip
    ok(npmdm("metrics", "jitter.csv", "--resample", "--out", tmp_path / "o", cwd=tmp_path))


@pytest.mark.parametrize(
    ("cols", "args", "needles"),
    [
        ({"y": None}, (), ("missing column 'y'", "--map y=")),
        ({"y": "nan_at_5"}, (), ("column 'y'", "NaN", "data row 6")),
        ({"y": "text"}, (), ("non-numeric value 'abc'",)),
        ({}, ("--unit", "mm"), ("--unit 'mm'",)),
        ({}, ("--map", "y=ypso"), ("no column 'ypso'",)),
        ({}, ("--map", "q=y"), ("'q' is not a signal",)),
    ],
    ids=["missing", "nan", "text", "unit", "map-column", "map-signal"],
)
def test_bad_logs_get_one_line_and_exit_2(tmp_path, cols, args, needles) -> None:
    t = np.arange(0.0, 0.5, 1e-3)
    frame = pd.DataFrame({"t": t, "r": np.zeros_like(t), "y": np.zeros_like(t)})
    for name, kind in cols.items():
        if kind is None:
            frame = frame.drop(columns=name)
        elif kind == "nan_at_5":
            frame.loc[5, name] = np.nan
        else:
            frame[name] = frame[name].astype(object)
            frame.loc[3, name] = "abc"
    frame.to_csv(tmp_path / "bad.csv", index=False)
    refused(npmdm("metrics", "bad.csv", *args, cwd=tmp_path), *needles)


def test_identify_refuses_a_log_without_segments_and_a_missing_file(tmp_path) -> None:
    t = np.arange(0.0, 1.0, 1e-3)
    pd.DataFrame({"t": t, "y": np.zeros_like(t), "u": np.zeros_like(t)}).to_csv(
        tmp_path / "still.csv", index=False
    )
    refused(npmdm("identify", "friction", "still.csv", cwd=tmp_path), "no constant-velocity")
    refused(npmdm("identify", "friction", "nope.csv", cwd=tmp_path), "nope.csv", "no such file")
    refused(npmdm("export-trace", "nope.npz", cwd=tmp_path), "nope.npz")


def test_metrics_of_an_exported_trace_use_the_runs_error_under_true_position(simulated) -> None:
    """With metrics.position "true" the run's error is r - x1, not r - y: the trace's own
    e column, so metrics of the exported trace equal the run's."""
    root = simulated["root"]
    cfg = root / "true_pos.yaml"
    spec = {**SHORT_IDENT, "name": "true_pos", "duration_s": 2.0}
    spec.update(metrics={"window_s": [0.5, None], "position": "true"})
    spec.update(sensor={"noise_std_m": 5e-9})  # r - y then differs from r - x1
    spec.update(traces={"save": True, "every": 1})
    cfg.write_text(yaml.safe_dump(spec))
    ok(npmdm("run", cfg, "--out", root / "true_pos", cwd=root))
    (trace,) = (root / "true_pos" / "traces").glob("*.npz")
    log = root / "true_pos.csv"
    ok(npmdm("export-trace", trace, "--out", log, cwd=root))
    ok(npmdm("metrics", log, "--out", root / "true_pos_metrics", cwd=root))
    got = pd.read_csv(root / "true_pos_metrics" / "runs.csv").iloc[0]
    run = pd.read_csv(root / "true_pos" / "runs.csv").iloc[0]
    for key in ("rmse_nm", "max_error_nm"):
        assert got[key] == pytest.approx(run[key], rel=1e-6), key
