"""A tiny tuning: one sine-sweep row of 2 s for training, one double step of 3 s held out."""

from __future__ import annotations

from pathlib import Path

import pytest

TUNING = """\
name: tiny_tune
controller: dfmrac
parameters:
  gains.2: {{bounds: [1.0e2, 1.0e4], scale: log}}{parameters}
training:
  - {{config: sine_sweep, rows: [5], set: {{duration_s: 2.0}}, models: {models}}}
held_out:
  - {{config: table16_17_double_steps, rows: [0], set: {{duration_s: 3.0}}, models: [nominal]}}
constraints: {constraints}
optimiser: {{method: least_squares, starts: 1, max_evaluations: 3, seed: 0}}
"""


def tuning_yaml(parameters: str = "", models: str = "[nominal]", constraints: str = "{}") -> str:
    """The tiny tuning with extra ``parameters`` lines, ``models`` and ``constraints``."""
    return TUNING.format(parameters=parameters, models=models, constraints=constraints)


@pytest.fixture(name="tuning_yaml")
def tuning_yaml_fixture():
    """:func:`tuning_yaml` (a fixture: another folder's conftest may be the one imported)."""
    return tuning_yaml


@pytest.fixture
def workdir(tmp_path: Path) -> Path:
    (tmp_path / "tiny_tune.yaml").write_text(tuning_yaml())
    return tmp_path
