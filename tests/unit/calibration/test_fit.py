"""End to end on the cheap synthetic target: recovery, --check, drift, Ctrl-C, leak guard."""

from __future__ import annotations

import json
import math

import pytest
from calibration_helpers import TRUE_SIGMA, calibration_yaml

from npmdm_cli.calibration import objective, session
from npmdm_cli.calibration.plans import runs_for
from npmdm_cli.calibration.protocol import PROTOCOLS, ProtocolViolation


@pytest.fixture
def fitted(workdir, synthetic_published):
    doc = session.calibrate(
        workdir / "tiny.yaml", results_root=workdir / "results", holdout=False,
        published=synthetic_published, echo=lambda s: None,
    )  # fmt: skip
    return workdir, doc


def test_recovers_known_noise_level(fitted):
    """The fit starts at 1.5 nm and must find the 0.6 nm that made the target: within 1 %."""
    workdir, doc = fitted
    sigma = doc["parameters"]["sensor.noise_std_m"]
    assert sigma == pytest.approx(TRUE_SIGMA, rel=0.01)
    assert doc["objective"] < 1e-5
    saved = json.loads((workdir / "results" / "tiny" / "calibration.json").read_text())
    assert saved["status"] == "finished"
    assert {c["split"] for c in saved["cells"]} == {"train"}
    assert len(saved["cells"]) == 6 and len(saved["history"]) == doc["n_evaluations"] <= 25
    ident = saved["identifiability"]
    assert len(ident["singular_values"]) == 1 and ident["singular_values"][0] > 0
    assert len(ident["profiles"]["sensor.noise_std_m"]) == 3
    assert (workdir / "results" / "tiny" / "fit.png").stat().st_size > 0
    assert (workdir / "machine" / "tiny.yaml").is_file()


def test_check_passes_then_detects_drift(fitted, monkeypatch, synthetic_published):
    workdir, doc = fitted
    monkeypatch.setattr(objective, "published_cells", lambda: synthetic_published)
    assert (
        session.check(workdir / "tiny.yaml", results_root=workdir / "r", echo=lambda s: None) == 0
    )
    ov = workdir / "machine" / "tiny.yaml"
    text = ov.read_text().replace("sensor.noise_std_m: ", "sensor.noise_std_m: 1.1e-9 #")
    ov.write_text(text)
    lines = []
    assert session.check(workdir / "tiny.yaml", results_root=workdir / "r", echo=lines.append) == 1
    assert "DRIFT" in lines[0]


def test_ctrl_c_keeps_the_best_point(workdir, synthetic_published, monkeypatch):
    real = objective.Evaluator.simulate_many
    calls = {"n": 0}

    def interrupting(self, plans, points):
        calls["n"] += len(points)  # one free parameter: every batch is one point
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real(self, plans, points)

    monkeypatch.setattr(objective.Evaluator, "simulate_many", interrupting)
    with pytest.raises(KeyboardInterrupt):
        session.calibrate(
            workdir / "tiny.yaml", results_root=workdir / "results",
            published=synthetic_published, echo=lambda s: None,
        )  # fmt: skip
    saved = json.loads((workdir / "results" / "tiny" / "calibration.json").read_text())
    assert saved["status"] == "interrupted"
    best = min(saved["history"], key=lambda h: h["objective"])
    assert len(saved["history"]) == 3
    assert saved["objective"] == best["objective"]
    assert saved["parameters"] == best["parameters"]


def test_no_holdout_cell_reaches_the_objective(workdir, synthetic_published, monkeypatch):
    """Instrument the objective: every cell it sums is a training cell; and a hold-out cell
    slipped into the training plan makes it raise."""
    seen: set = set()
    real = objective.Evaluator.residuals_of

    def spy(self, cells):
        seen.update(
            zip(cells["table"], cells["row"], cells["controller"], cells["metric"], strict=True)
        )
        return real(self, cells)

    monkeypatch.setattr(objective.Evaluator, "residuals_of", spy)
    session.calibrate(
        workdir / "tiny.yaml", results_root=workdir / "results", holdout=True,
        published=synthetic_published, echo=lambda s: None, max_evaluations=3,
    )  # fmt: skip
    proto = PROTOCOLS["thesis_simulation"]
    assert seen and all(proto.split(t, c) == "train" for t, _, c, _ in seen)
    saved = json.loads((workdir / "results" / "tiny" / "calibration.json").read_text())
    held = [c for c in saved["cells"] if c["split"] == "holdout"]
    assert held and not {(c["table"], c["row"], c["controller"], c["metric"]) for c in held} & seen

    from npmdm_cli.calibration.config import load_calibration

    cfg, _ = load_calibration(workdir / "tiny.yaml")
    ev = objective.Evaluator(
        cfg, workdir / "tiny.yaml", workdir / "s", published=synthetic_published
    )
    cells = ev.train[0].cells
    ev.train[0].cells = cells.assign(table=[14] + list(cells["table"][1:]))  # a leak
    with pytest.raises(ProtocolViolation):
        ev.evaluate({"sensor.noise_std_m": 1e-9})


def test_diverging_runs_are_a_penalty_not_a_crash(workdir, synthetic_published):
    """Every run fails: 0.1 mm of sensor noise drives |x1| past a position bound just above
    the 100 nm reference (validate accepts the config; the run diverges). Each cell counts
    |log10| = 3; as no point ran at all, the outcome is a failure: one message naming the
    runs' reason, calibration.json with status failed, and no overlay."""
    (workdir / "tiny.yaml").write_text(
        (workdir / "tiny.yaml")
        .read_text()
        .replace(
            "sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log, initial: 1.5e-9}",
            "plant.position_bound_m: {bounds: [1.1e-7, 1.2e-7], scale: log}",
        )
        + "fixed:\n  sensor.noise_std_m: 1.0e-4\n"
    )
    with pytest.raises(session.CalibrationFailed, match="every one of the 2 evaluated") as exc:
        session.calibrate(
            workdir / "tiny.yaml", results_root=workdir / "results", holdout=False,
            published=synthetic_published, echo=lambda s: None, max_evaluations=2,
        )  # fmt: skip
    assert "diverged" in str(exc.value) and "no overlay written" in str(exc.value)
    doc = json.loads((workdir / "results" / "tiny" / "calibration.json").read_text())
    assert doc["status"] == "failed"
    assert not list((workdir / "results").rglob("*.yaml"))  # no overlay anywhere
    assert doc["objective"] == pytest.approx(9.0)
    assert all(h["failed_runs"] == 3 for h in doc["history"])
    assert all(c["simulated"] is None for c in doc["cells"])
    assert math.isfinite(doc["objective"])


def test_fixed_settings_reach_every_run_and_the_overlay(workdir, synthetic_published, monkeypatch):
    """`fixed:` is set in every training and hold-out run, written into the overlay, and
    --check refuses an overlay whose fixed value differs from the config's."""
    from npmdm_cli.calibration.config import load_calibration
    from npmdm_cli.config.errors import ConfigError

    text = (workdir / "tiny.yaml").read_text().replace("max_evaluations: 25", "max_evaluations: 2")
    (workdir / "tiny.yaml").write_text(text + "fixed:\n  plant.k_atg: 250.0\n")
    cfg, _ = load_calibration(workdir / "tiny.yaml")
    ev = objective.Evaluator(
        cfg, workdir / "tiny.yaml", workdir / "s", published=synthetic_published
    )
    plans = ev.train + ev.holdout_plans()
    assert len(plans) > len(ev.train)
    for p in plans:
        runs = runs_for(p, ev.values_for(p, {"sensor.noise_std_m": 1e-9}))
        assert {r.scenario.plant.k_atg for r in runs} == {250.0}, p.name
    doc = session.calibrate(
        workdir / "tiny.yaml", results_root=workdir / "results", holdout=False,
        published=synthetic_published, echo=lambda s: None,
    )  # fmt: skip
    assert doc["fixed"] == {"plant.k_atg": 250.0}
    ov = workdir / "machine" / "tiny.yaml"
    assert session.read_overlay(ov).plant["plant.k_atg"] == 250.0
    monkeypatch.setattr(objective, "published_cells", lambda: synthetic_published)
    assert session.check(workdir / "tiny.yaml", results_root=workdir / "r", echo=print) == 0
    ov.write_text(ov.read_text().replace("plant.k_atg: 250.0", "plant.k_atg: 300.0"))
    with pytest.raises(ConfigError, match="a fixed value differs"):
        session.check(workdir / "tiny.yaml", results_root=workdir / "r", echo=print)


def test_fixed_booleans_stay_booleans(workdir):
    """``fixed: {KEY: false}`` reaches the overlay as ``false``, not as the float 0.0."""
    from npmdm_cli.calibration.config import load_calibration

    text = (workdir / "tiny.yaml").read_text()
    (workdir / "tiny.yaml").write_text(
        text + "fixed:\n  controller_defaults.pi_sfc.feedforward: false\n"
    )
    cfg, _ = load_calibration(workdir / "tiny.yaml")
    assert cfg.fixed["controller_defaults.pi_sfc.feedforward"] is False
    from npmdm_cli.calibration.output import Overlay

    ov = Overlay(name="t", implementation={"controller_defaults.pi_sfc.feedforward": False})
    assert ov.implementation["controller_defaults.pi_sfc.feedforward"] is False


def test_batched_jacobian_is_the_sequential_fit(workdir, synthetic_published, monkeypatch):
    """scipy's finite-difference points go through one batch per Jacobian (``workers``);
    the fit's path (every evaluated point and objective) is the one without the batch."""
    from npmdm_cli.calibration import optimise

    two = (
        "\n  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log, initial: 1.5e-9}"
        "\n  plant.friction.coulomb_N: {bounds: [0.01, 1.0], scale: log, initial: 0.1}"
    )
    (workdir / "tiny.yaml").write_text(calibration_yaml(parameters=two))

    def fit(tag):
        session.calibrate(
            workdir / "tiny.yaml", results_root=workdir / tag, holdout=False,
            published=synthetic_published, echo=lambda s: None, max_evaluations=8,
        )  # fmt: skip
        return json.loads((workdir / tag / "tiny" / "calibration.json").read_text())["history"]

    sizes = []
    real = objective.Evaluator.simulate_many

    def spy(self, plans, points):
        sizes.append(len(points))
        return real(self, plans, points)

    monkeypatch.setattr(objective.Evaluator, "simulate_many", spy)
    batched = fit("batched")
    assert 2 in sizes  # the two columns of a Jacobian ran as one batch
    monkeypatch.setattr(optimise, "batch_map", lambda ev, count=True: None)
    sequential = fit("sequential")
    key = [(h["parameters"], h["objective"]) for h in batched]
    want = [(h["parameters"], h["objective"]) for h in sequential]
    # a batch runs whole or not at all: the budget may stop it one Jacobian column earlier
    assert key == want[: len(key)] and len(key) >= len(want) - 1
