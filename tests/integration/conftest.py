"""Fixtures shared by the command-line tests of this folder (``test_cli_*.py``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from cli_helpers import run_ok, sweep_config, write_config  # tests/integration/cli_helpers.py


@pytest.fixture(scope="session")
def sweep_run(tmp_path_factory) -> tuple[Path, Path, Any]:
    """A sweep run (2 amplitudes x 2 controllers): its config, its folder and the result.

    Shared by every test that requests it; they only read it (or copy it).
    """
    root = tmp_path_factory.mktemp("sweep")
    cfg_path = write_config(root / "sweep.yaml", sweep_config())
    out = root / "out"
    result = run_ok(cfg_path, out)
    return cfg_path, out, result
