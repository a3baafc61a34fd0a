"""Fixtures of the cheap synthetic calibration (the helpers themselves are in
``calibration_helpers.py``: a conftest is not a module to import, since another folder's
conftest may be the one ``import conftest`` finds)."""

from __future__ import annotations

from pathlib import Path

import pytest
from calibration_helpers import EXPERIMENT, calibration_yaml, simulated_published


@pytest.fixture
def workdir(tmp_path: Path) -> Path:
    (tmp_path / "tiny_noise.yaml").write_text(EXPERIMENT)
    (tmp_path / "tiny.yaml").write_text(calibration_yaml())
    return tmp_path


@pytest.fixture(scope="session")
def synthetic_published(tmp_path_factory):
    """Published cells with Table 3 replaced by the tiny experiment simulated at TRUE_SIGMA."""
    d = tmp_path_factory.mktemp("target")
    return simulated_published(d, {"tiny_noise.yaml": EXPERIMENT}, calibration_yaml())
