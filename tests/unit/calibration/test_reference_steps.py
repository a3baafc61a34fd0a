"""The reference and measurement unknowns as calibration parameters.

The open keys of an experiment (the step references' limit law, waypoints and dwells,
the metric window) are free parameters by dotted path, list elements included; every
other experiment key stays refused. The shipped configs/calibration/reference_steps.yaml
loads, builds its training plans and sets each parameter where it says, without a run.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from npmdm_cli.calibration.config import check_path, load_calibration
from npmdm_cli.calibration.objective import Evaluator
from npmdm_cli.calibration.output import part_of
from npmdm_cli.calibration.plans import initial_values, plan, runs_for
from npmdm_cli.calibration.protocol import published_cells

ROOT = Path(__file__).resolve().parents[3]
SHIPPED = ROOT / "configs" / "calibration" / "reference_steps.yaml"


@pytest.mark.parametrize(
    "path",
    [
        "reference.scaling.a_ref_m_s2",
        "reference.scaling.j_ref_m_s3",
        "reference.scaling.accel_exponent",
        "reference.scaling.jerk_exponent",
        "reference.waypoints_m.0",
        "reference.dwell_s",
        "reference.dwell_s.1",
        "metrics.window_s.0",
        "metrics.window_s.1",
    ],
)
def test_open_unknowns_are_free_parameters(path):
    assert check_path(path) is None
    assert part_of(path) == "implementation"  # how the test was run, not physics


@pytest.mark.parametrize(
    ("path", "why"),
    [
        ("reference.v_max_m_s", "defines the experiment"),
        ("reference.kind", "defines the experiment"),
        ("metrics.position", "defines the experiment"),
        ("reference.scaling.bogus", "unknown key 'bogus'"),
        ("reference.scaling", "a section, not a value"),
    ],
)
def test_the_experiment_itself_stays_refused(path, why):
    assert why in (check_path(path) or "")


def test_list_elements_are_set_by_dotted_path():
    """plans.runs_for sets ``reference.waypoints_m.0`` and ``metrics.window_s.0``."""
    cells = published_cells()
    cells = cells[(cells["table"] == 16) & (cells["row_label"] == "Multi-step")]
    cells = cells[cells["controller"] == "old_mrac_machine"].assign(split="train", weight=1.0)
    free = ["reference.waypoints_m.0", "metrics.window_s.0"]
    p = plan(ROOT / "configs" / "table16_17_multi_step.yaml", cells, free)
    (run,) = runs_for(p, {"reference.waypoints_m.0": 2.5e-3, "metrics.window_s.0": 0.75})
    assert run.scenario.reference.waypoints_m == [2.5e-3, -1.0e-3, 0.0]
    assert run.scenario.metrics.window_s == (0.75, None)


def test_shipped_config_loads_and_its_parameters_resolve(tmp_path):
    cfg, _ = load_calibration(SHIPPED)
    assert cfg.protocol == "machine_baseline"
    ev = Evaluator(cfg, SHIPPED, tmp_path / "scratch")  # plans, and every bound valid
    start = initial_values(cfg)
    by_label = {p.label: p for p in ev.train}
    assert set(by_label) == {
        "table18_19_velocity_sweep",
        "table16_17_double_steps",
        "table16_17_multi_step",
    }
    assert set(ev.train[0].cells["controller"]) == {"pi_sfc", "old_mrac_machine"}
    sweep = runs_for(by_label["table18_19_velocity_sweep"], ev.values_for(ev.train[0], start))
    ref, law = sweep[0].scenario.reference, sweep[0].scenario.reference.scaling
    assert law.a_ref_m_s2 == start["reference.scaling.a_ref_m_s2@steps"]
    assert law.j_ref_m_s3 == start["reference.scaling.j_ref_m_s3@steps"]
    assert law.accel_exponent == start["reference.scaling.accel_exponent@t1819"]
    assert law.jerk_exponent == start["reference.scaling.jerk_exponent@t1819"]
    assert sweep[0].scenario.metrics.window_s[0] == start["metrics.window_s.0@t1819"]
    assert ref.step_limits() != (1.0e-3, 1.5e-3)  # the law, not today's limits, acts
    assert sweep[0].scenario.plant.friction_model == "lugre"  # the machine model, fixed
    double = by_label["table16_17_double_steps"]
    (run, *_) = runs_for(double, ev.values_for(double, start))
    assert run.scenario.reference.scaling.a_ref_m_s2 == start["reference.scaling.a_ref_m_s2@steps"]
    assert run.scenario.reference.scaling.accel_exponent is None  # fixed limits: no law
    # the fit never sees an adaptive cell
    assert all(set(p.cells["controller"]) <= {"pi_sfc", "old_mrac_machine"} for p in ev.train)
