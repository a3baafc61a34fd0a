"""Configs and checks shared by the command-line tests: ``test_cli_*.py``, ``test_configs.py``.

Configs are tiny (0.05 s at 10 kHz, two controllers, at most two scenarios):
:func:`minimal_config`, :func:`write_config`, :func:`sweep_config`, and :data:`BASE_TEXT`
(a valid config as text, whose lines the config-error tests replace with
:func:`replace_line`). The checks: :func:`assert_ok` (exit 0) and :func:`assert_config_error`
(exit 2 with a message). The CLI itself and the readers of an experiment come from
``helpers.py``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from helpers import (  # noqa: F401, I001  (tests/integration/helpers.py; re-exported)
    assert_no_traceback,
    cli,
    read_manifest,
    read_runs,
    run_ok,
)

SWEEP_KEY = "reference.amplitude_m"
AMPLITUDES = [1e-6, 3e-6]
CONTROLLERS = ["pi_sfc", "dfmrac"]


def minimal_config(**top: Any) -> dict[str, Any]:
    """A small valid config (0.05 s, two controllers, sensor noise on); ``top`` overrides."""
    cfg: dict[str, Any] = {
        "name": "tiny",
        "duration_s": 0.05,
        "sample_time_s": 1e-4,
        "controllers": list(CONTROLLERS),
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "sensor": {"noise_std_m": 1e-9},
    }
    cfg.update(top)
    return cfg


def write_config(path: Path, cfg: dict[str, Any] | None = None, **top: Any) -> Path:
    """Write ``cfg`` (default: ``minimal_config(**top)``) as YAML to ``path``."""
    data = minimal_config(**top) if cfg is None else cfg
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def sweep_config(values: list[Any] | None = None, key: str = SWEEP_KEY, **top: Any) -> dict:
    """``minimal_config`` with a one-key product sweep."""
    return minimal_config(
        sweep={"product": {key: list(AMPLITUDES if values is None else values)}}, **top
    )


def assert_ok(result) -> None:
    assert result.exit_code == 0, f"exit {result.exit_code}\n{result.output}"
    assert_no_traceback(result)


def assert_config_error(result, *needles: str) -> None:
    """Exit 2, no traceback, and every needle on stderr."""
    assert result.exit_code == 2, f"exit {result.exit_code}\n{result.output}"
    assert_no_traceback(result)
    assert result.stderr.strip(), "no message on stderr"
    for needle in needles:
        assert needle in result.stderr, f"{needle!r} not in stderr:\n{result.stderr}"


BASE_TEXT = """\
name: tiny
duration_s: 0.05
sample_time_s: 1.0e-4
controllers: [pi_sfc, dfmrac]
reference:
  kind: sine
  amplitude_m: 1.0e-6
  frequency_hz: 5.0
"""
# Lines 1-8 above; extra text starts at line 9.


def replace_line(line_no: int, new: str) -> str:
    """:data:`BASE_TEXT` with its line ``line_no`` (1-based) replaced by ``new``."""
    lines = BASE_TEXT.splitlines(keepends=True)
    lines[line_no - 1] = new + "\n"
    return "".join(lines)
