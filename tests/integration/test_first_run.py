"""A run on an empty numba cache says once that it compiles the kernel; a warm one does not."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
MESSAGE = "compiling the simulation kernel (one time, about "


@pytest.mark.slow
def test_the_compile_is_announced_once_on_a_cold_cache_only(tmp_path) -> None:
    cfg = yaml.safe_load((ROOT / "configs" / "sine_sweep.yaml").read_text())
    cfg.update(duration_s=1.5, controllers=["pi_sfc", "dfmrac"])
    cfg.pop("sweep")
    cfg["metrics"] = {"window_s": [1.0, None]}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    env = {
        **os.environ,
        "PYTHONPATH": str(ROOT),
        "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
        "XDG_CACHE_HOME": str(tmp_path / "xdg"),
    }
    env.pop("CI", None)

    def run(out: str) -> str:
        cmd = [sys.executable, "-m", "npmdm_cli.cli", "run", str(path), "--jobs", "2"]
        p = subprocess.run(
            [*cmd, "--out", str(tmp_path / out)], capture_output=True, text=True, env=env, cwd=ROOT
        )
        assert p.returncode == 0, p.stderr
        return p.stderr

    cold = run("cold")
    assert cold.count(MESSAGE) == 1, cold
    assert (tmp_path / "xdg" / "npmdm" / "compile-seconds.json").is_file()  # the next estimate
    warm = run("warm")
    assert MESSAGE not in warm, warm
