"""``npmdm bench`` and the benchmark suite keep their fields; the batch kernel is the serial one.

* ``npmdm bench`` runs the kernel alone without a checkout (one line says the baselines
  need ``benchmarks/`` and ``tests/reference/``), ``--full`` delegates to
  ``benchmarks/speed.py`` with both ratios, and a bad folder or preset is a user's error.
* ``kernel.simulate_batch`` (numba threads) gives the serial kernel's results.
* ``benchmarks/kernel_variants.py`` still patches the current kernel.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from npmdm_cli.bench import NO_SUITE, bench_config, find_benchmarks, load_module, truncate
from npmdm_cli.cli import app
from npmdm_cli.engine.batch import simulate_batch
from npmdm_cli.study.simulation import batch_args, prepare, run, run_statistics

ROOT = Path(__file__).resolve().parents[2]
BENCH_DIR = ROOT / "benchmarks"
# the module name benchmarks/speed.py gives it: one copy when several load it
IV = load_module(
    ROOT / "tests" / "reference" / "solve_ivp_loop.py", "npmdm_reference_solve_ivp_loop"
)


def test_simulate_batch_matches_serial():
    cfg = bench_config(0.03)
    ctrls = {c.label: c for c in cfg.controllers}
    inputs = [
        prepare(cfg, ctrls["pi_sfc"], 1),
        truncate(prepare(cfg, ctrls["dfmrac_un"], 2), 170),
        prepare(cfg, ctrls["new_mrac"], 3),
    ]
    batch, e_out, w_out = batch_args(inputs)
    status, done, n_sat, w_sq = simulate_batch(batch, e_out, w_out)
    for j, inp in enumerate(inputs):
        out = run(inp)
        assert status[j] == out.status and done[j] == out.samples_done
        stats = run_statistics(inp.kernel.run, done[j], n_sat[j], w_sq[j])
        assert stats["w_norm_max"] == out.w_norm_max
        assert stats["saturation_fraction"] == out.saturation_fraction
        np.testing.assert_array_equal(e_out[j, : inp.n_steps], out.e)
        np.testing.assert_array_equal(w_out[j, : inp.n_features], out.w_final)
    assert np.isnan(e_out[1, 170:]).all()


def test_bench_full_json_fields():
    """``--full`` delegates to benchmarks/speed.py: the rows carry both ratios."""
    argv = ["bench", "--json", "--full", "--duration", "0.02", "--repeat", "1"]
    argv += ["--preset", "pi_sfc", "--preset", "dfmrac"]
    argv += [
        "--python-duration",
        "0.005",
        "--ivp-duration",
        "0.002",
        "--benchmarks",
        str(BENCH_DIR),
    ]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 0, res.output
    rows = json.loads(res.output)
    assert [r["controller"] for r in rows] == ["pi_sfc", "dfmrac"]
    for r in rows:
        for key in ("steps_per_s", "ns_per_step", "ratio_vs_python", "ivp_steps_per_s"):
            assert isinstance(r[key], float) and r[key] > 0, key
        assert r["adaptive_ns_per_step"] >= 0
        assert r["substeps_per_s"] == pytest.approx(r["steps_per_s"] * r["substeps"])
        assert r["ns_per_step"] == pytest.approx(1e9 / r["steps_per_s"])
        assert r["ratio_vs_python"] == pytest.approx(r["steps_per_s"] / r["python_steps_per_s"])
    assert "PI-SFC" in rows[1]["ivp_model"] and "not an ODE" in rows[1]["ivp_model"]
    # the loop runs the PI-SFC in the derivative-free law's place: no ratio against it
    assert rows[0]["ivp_compares"] and rows[0]["ratio_vs_solve_ivp"] > 0
    assert rows[1]["ivp_compares"] is False and rows[1]["ratio_vs_solve_ivp"] is None


def test_adaptive_cost_below_the_resolution_is_marked_not_negative():
    speed = load_module(BENCH_DIR / "speed.py", "npmdm_benchmarks_speed")
    rows = [
        {"controller": "pi_sfc", "ns_per_step": 1000.0},
        {"controller": "dfmrac", "ns_per_step": 900.0},  # noise: faster than the PI-SFC
        {"controller": "dfmrac_un", "ns_per_step": 1030.0},  # 30 ns < 5 % of 1000
        {"controller": "new_mrac", "ns_per_step": 1200.0},
    ]
    speed.set_adaptive(rows)
    assert [r["adaptive_ns_per_step"] for r in rows] == [0.0, 0.0, 30.0, 200.0]
    assert [speed._adaptive(r) for r in rows] == ["0", "<50", "<50", "200"]
    assert speed.ivp_compares(IV, "integral") and speed.ivp_compares(IV, "none")
    assert not speed.ivp_compares(IV, "derivative_free")


def _npmdm(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """``npmdm ARGS`` in a real interpreter, run from ``cwd``, no benchmarks/ hint in the env."""
    env = {k: v for k, v in os.environ.items() if k != "NPMDM_BENCHMARKS_DIR"}
    cmd = [sys.executable, "-c", "from npmdm_cli.cli import main; main()", *args]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


def test_thin_bench_runs_the_kernel_without_a_checkout(tmp_path, monkeypatch):
    """Kernel rows only; the missing suite is one line, and ``--full`` is a user's error."""
    import npmdm_cli.bench as B

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("NPMDM_BENCHMARKS_DIR", raising=False)
    monkeypatch.setattr(B, "__file__", str(tmp_path / "pkg" / "npmdm_cli" / "bench.py"))
    assert find_benchmarks() is None
    argv = ["bench", "--duration", "0.02", "--repeat", "2", "--preset", "dfmrac"]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 0, res.output
    lines = res.output.strip().splitlines()
    assert lines[0].split()[:3] == ["controller", "law", "features"]
    assert lines[1].split()[0] == "dfmrac" and len(lines) == 3
    assert lines[-1] == B.NO_SUITE
    quiet = CliRunner().invoke(app, [*argv, "-q"])
    assert quiet.exit_code == 0 and B.NO_SUITE not in quiet.output
    full = CliRunner().invoke(app, [*argv, "--full"])
    assert full.exit_code == 2 and B.NO_SUITE in full.output
    assert "Traceback" not in full.output


def test_thin_bench_json_in_a_subprocess(tmp_path):
    """The real command from a folder without benchmarks/: JSON rows of the kernel alone."""
    res = _npmdm(["bench", "--json", "--duration", "0.02", "--repeat", "2"], tmp_path)
    assert res.returncode == 0, res.stderr
    rows = json.loads(res.stdout)
    assert [r["controller"] for r in rows] == [c.label for c in bench_config().controllers]
    for r in rows:
        assert r["samples"] == 200 and r["ns_per_step"] == pytest.approx(1e9 / r["steps_per_s"])
        assert r["real_time_factor"] == pytest.approx(r["steps_per_s"] * 1e-4)
        assert "ratio_vs_python" not in r


def test_bench_full_from_an_installed_package_says_how_to_get_the_baselines(tmp_path):
    """The package alone (as pip installs it: no benchmarks/, no tests/), a real process:
    ``--full`` is one line naming what it needs and how to point at it, exit 2."""
    import shutil

    import npmdm_cli

    site = tmp_path / "site"
    src = Path(npmdm_cli.__file__).resolve().parent
    shutil.copytree(src, site / "npmdm_cli", ignore=shutil.ignore_patterns("__pycache__"))
    work = tmp_path / "work"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "NPMDM_BENCHMARKS_DIR"}
    env["PYTHONPATH"] = str(site)
    code = "import npmdm_cli, sys; from npmdm_cli.cli import main; print(npmdm_cli.__file__, file=sys.stderr); main()"
    argv = ["bench", "--full", "--duration", "0.02", "--repeat", "1", "--preset", "pi_sfc"]
    res = subprocess.run(
        [sys.executable, "-c", code, *argv],
        cwd=work, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    loaded, *message = res.stderr.strip().splitlines()
    assert Path(loaded).resolve().is_relative_to(site), loaded  # the copy, not the checkout
    assert res.returncode == 2 and res.stdout == ""
    assert len(message) == 1 and message[0].endswith(f"--full: {NO_SUITE}"), message
    assert "tests/reference/" in message[0] and "--benchmarks DIR" in message[0]


def test_bench_rejects_bad_benchmarks_folder(tmp_path):
    argv = ["bench", "--benchmarks", str(tmp_path), "--duration", "0.02", "--repeat", "1"]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 2 and str(tmp_path) in res.output


def test_bench_rejects_unknown_preset():
    res = CliRunner().invoke(app, ["bench", "--preset", "nope", "--duration", "0.02"])
    assert res.exit_code == 2


def test_kernel_variants_patch_every_numba_decorator_of_the_current_kernel(tmp_path):
    """Every variant of benchmarks/kernel_variants.py applies to the package as it is now."""
    import shutil

    sys.path.insert(0, str(BENCH_DIR))
    try:
        import kernel_variants as KV
    finally:
        sys.path.remove(str(BENCH_DIR))
    for name, patches in KV.VARIANTS.items():
        root = tmp_path / name
        shutil.copytree(
            KV._package_dir(), root / "npmdm_cli", ignore=shutil.ignore_patterns("__pycache__")
        )
        KV.apply(root, patches)
        if patches:  # every decorator of the loop carries the variant's setting (or none)
            loop = (root / "npmdm_cli" / "engine" / "loop.py").read_text()
            decorators = re.findall(r"njit\([^)]*\)", loop)
            assert decorators, name
            if name == "error_model_python":
                assert not any("error_model" in d for d in decorators), name
            else:
                setting = patches[0][1].split("(", 1)[1].split(",")[0]  # e.g. fastmath=True
                assert all(setting in d for d in decorators), (name, setting)
    with pytest.raises(ValueError, match="matches nothing"):
        KV.apply(tmp_path / "baseline", [("no such decorator", "")])


def test_a_preset_the_solve_ivp_loop_refuses_leaves_its_columns_empty():
    """The loop raises on what it does not model (a new law, say): the bench row says so
    in ``ivp_model`` and times nothing, instead of failing the whole bench."""
    from types import SimpleNamespace

    from npmdm_cli.study.simulation import prepare

    speed = load_module(BENCH_DIR / "speed.py", "npmdm_benchmarks_speed")
    cfg = bench_config(0.01)
    inputs = prepare(cfg, cfg.controllers[0], 1)

    def refuse(*_args, **_kw):
        raise ValueError("solve_ivp baseline: law 'new_law' is not modelled")

    pl = SimpleNamespace(run=lambda _inputs: None)
    iv = SimpleNamespace(pilot_atol=refuse, simulate=refuse)
    row = speed._baselines((pl, iv), cfg, inputs, 0.002, 0.002, 1)
    assert row["ivp_model"] == "not modelled: solve_ivp baseline: law 'new_law' is not modelled"
    assert "ivp_steps_per_s" not in row and row["python_steps_per_s"] > 0
