"""The configuration and ``npmdm validate`` stay free of numba and scipy.signal (issue 10).

Start-up is the cost of the CLI's imports: numba (~1 s) and scipy.signal (~2 s) belong to
the engine and the report, never to loading or validating a config. scipy.linalg (~0.2 s,
a third of a validate) neither: validate decides a design by numpy where the verdict is
certain (:mod:`npmdm_cli.study.design_check`), with an empty user cache (a fresh clone) too.
Each check runs in a fresh interpreter, since this test session has long imported all of them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
HEAVY = ("numba", "scipy.signal", "scipy.stats", "pandas", "matplotlib")
#: Imported only to solve a design whose verdict numpy cannot make certain.
SOLVER = ("scipy.linalg",)

VALIDATE = """
from pathlib import Path
from npmdm_cli.cli.configs import validate_cmd
validate_cmd([Path({config!r})], None)
"""


def _modules_after(
    code: str, modules: tuple[str, ...] = HEAVY, cache: Path | None = None
) -> dict[str, bool]:
    """Which of ``modules`` are in ``sys.modules`` after ``code`` ran in a new interpreter.

    ``cache`` is the user cache folder (``XDG_CACHE_HOME``) of that interpreter, if given.
    """
    probe = (
        f"{code}\nimport json, sys\nprint(json.dumps({{m: m in sys.modules for m in {modules!r}}}))"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if cache is not None:
        env["XDG_CACHE_HOME"] = str(cache)
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, env=env
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "code",
    [
        "import npmdm_cli.config",
        "import npmdm_cli.config.schema",
        "import npmdm_cli.config.loader",
        "import npmdm_cli.cli",
        "import npmdm_cli.models.friction, npmdm_cli.models.plant_setup",
        "import npmdm_cli.control.design, npmdm_cli.study.design_check",
    ],
)
def test_config_imports_no_heavy_module(code: str) -> None:
    loaded = _modules_after(code, HEAVY + SOLVER)
    assert not any(loaded.values()), f"{code} imports {[m for m, v in loaded.items() if v]}"


@pytest.mark.parametrize("config", ["configs/sine_sweep.yaml", "configs/table02_sine_sim.yaml"])
def test_validate_code_path_no_heavy_module(config: str, tmp_path: Path) -> None:
    """``npmdm validate`` (schema, run matrix, every distinct design) loads no heavy module
    and no scipy.linalg, with an empty user cache folder (nothing recorded anywhere)."""
    code = VALIDATE.format(config=str(ROOT / config))
    loaded = _modules_after(code, HEAVY + SOLVER, cache=tmp_path)
    assert not any(loaded.values()), f"validate {config} imports {loaded}"


def test_a_design_on_the_axis_is_solved(tmp_path: Path) -> None:
    """The probe sees the fallback: a zero integrator weight is decided by the solve."""
    config = tmp_path / "c.yaml"
    config.write_text(
        "name: t\nduration_s: 0.05\ncontrollers: [pi_sfc]\n"
        "reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 5.0}\n"
        "design: {q_lqr: [1.0e+8, 1.0e+3, 0.0]}\n"
    )
    code = f"""
from pathlib import Path
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.study.experiment import build_runs
try:
    build_runs(Path({str(config)!r}), None)
except ConfigError as exc:
    assert "not Hurwitz" in str(exc), exc
else:
    raise AssertionError("accepted")
"""
    assert _modules_after(code, SOLVER, cache=tmp_path)["scipy.linalg"]


def test_probe_sees_a_heavy_import() -> None:
    """The probe itself works: importing the engine does load numba."""
    assert _modules_after("import npmdm_cli.engine.loop")["numba"]
