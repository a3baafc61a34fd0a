"""Every shipped tuning example (configs/tune/) loads, and its scenarios and models resolve."""

from __future__ import annotations

from pathlib import Path

import pytest

from npmdm_cli.tuning.evaluator import make_cases
from npmdm_cli.tuning.paths import load_tuning

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = sorted((REPO / "configs" / "tune").glob("*.yaml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_an_example_resolves(path):
    cfg, _ = load_tuning(path)
    assert cfg.name == path.stem  # results/<name> and the overlay are named after the file
    cases = make_cases(cfg, path, REPO / "configs")
    models = {c.model for c in cases if c.group != "drift"}
    named = {m for s in [*cfg.training, *cfg.held_out] for m in s.models}
    assert models and (models == named or "machine_ensemble" in named), (models, named)


def test_the_cross_validated_examples_run_on_machine_cv_h3():
    robust, _ = load_tuning(REPO / "configs" / "tune" / "dfmrac_robust_cv.yaml")
    assert robust.objective.aggregate == "worst"
    assert {m for s in robust.held_out for m in s.models} == {"machine", "machine_cv_h3"}
