"""Scenario events are marked on the time plots (robustness scenarios)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from npmdm_cli.report.figures.common import mark_events, scenario_events  # noqa: E402


def test_scenario_events_from_the_resolved_config():
    cfg = {
        "scenario": {
            "events": [
                {"kind": "dropout", "at_s": 7.0, "samples": 10},
                {"kind": "plant", "parameter": "mass_kg", "at_s": 5.0, "factor": 1.2},
                {"kind": "outliers", "at_s": 4.0, "duration_s": 0.005, "amplitude_m": 5e-8},
            ]
        }
    }
    assert scenario_events(cfg) == [(4.0, "outliers"), (5.0, "mass_kg"), (7.0, "dropout")]
    assert scenario_events({}) == []
    assert scenario_events({"scenario": None}) == []


def test_mark_events_draws_one_labelled_line_per_event():
    fig, axes = plt.subplots(2, 1)
    mark_events(axes, [(1.0, "mass_kg"), (2.5, "dropout")], label=True)
    xs = [line.get_xdata()[0] for line in axes[0].get_lines()]
    assert xs == [1.0, 2.5]
    assert len(axes[1].get_lines()) == 2
    labels = [line.get_label() for line in axes[0].get_lines()]
    assert labels == ["event at 1 s: mass_kg", "event at 2.5 s: dropout"]
    assert all(line.get_label().startswith("_") for line in axes[1].get_lines())
    plt.close(fig)
