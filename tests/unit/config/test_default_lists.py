"""An index into a list the config leaves to its default sets an item of the default.

``--set design.q_lqr.2=1e15`` on a config without ``q_lqr`` sets the third weight of
Table 11's Q (Eq. 16-19), and ``controllers.0.gains.1`` the second gain of the preset's
Table 12 diagonal; before, the index became a mapping key and the schema refused it.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import apply_override, default_list, set_path
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.models.parameters.table11 import TABLE11_Q_LQR
from npmdm_cli.study.matrix import expand

BASE = {
    "duration_s": 2.0,
    "controllers": ["pi_sfc", "dfmrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 1.0},
}


def test_an_index_into_the_default_q_sets_one_weight():
    raw = copy.deepcopy(BASE)
    assert set_path(raw, "design.q_lqr.2", 1e15) == ("design", "q_lqr", 2)
    assert raw["design"]["q_lqr"] == [TABLE11_Q_LQR[0], TABLE11_Q_LQR[1], 1e15]
    cfg = ExperimentConfig.model_validate(raw)
    assert cfg.design.q_lqr == (TABLE11_Q_LQR[0], TABLE11_Q_LQR[1], 1e15)


def test_an_index_into_a_presets_gains_sets_one_gain():
    raw = copy.deepcopy(BASE)
    set_path(raw, "controllers.1.gains.-1", 7.0)
    gains = list(PRESETS["dfmrac"][2])
    assert raw["controllers"][1] == {"preset": "dfmrac", "gains": [*gains[:-1], 7.0]}
    assert ExperimentConfig.model_validate(raw).controllers[1].gains == [*gains[:-1], 7.0]


def test_an_index_into_the_derivative_free_laws_omega():
    raw = copy.deepcopy(BASE)
    set_path(raw, "controllers.1.omega.0", 0.5)
    omega = ExperimentConfig.model_validate(raw).controllers[1].law_features_gains()[3]
    assert omega == (0.5, *PRESETS["dfmrac"][3][1:])


def test_the_filled_in_window_and_a_written_list_are_the_configs():
    raw = copy.deepcopy(BASE)
    set_path(raw, "metrics.window_s.1", 1.5)  # the default window is [min(1, T/2), None]
    assert raw["metrics"]["window_s"] == [1.0, 1.5]
    raw["design"] = {"q_lqr": [1.0, 2.0, 3.0]}
    set_path(raw, "design.q_lqr.0", 5.0)
    assert raw["design"]["q_lqr"] == [5.0, 2.0, 3.0]


def test_an_index_past_the_default_and_an_invalid_config_are_refused():
    raw = copy.deepcopy(BASE)
    with pytest.raises(ConfigError, match=r"index 3 is out of range for design.q_lqr \(length 3\)"):
        apply_override(raw, "design.q_lqr.3", "1")
    assert default_list({"duration_s": "x"}, ("design", "q_lqr")) is None


def test_a_sweep_over_one_item_of_a_default_list():
    raw = {**copy.deepcopy(BASE), "sweep": {"product": {"design.q_lqr.2": [1e14, 1e15]}}}
    runs = expand(raw, "t.yaml", {})
    assert sorted({r.scenario.design.q_lqr[2] for r in runs}) == [1e14, 1e15]


def test_validate_accepts_an_indexed_set_into_the_default_q(tmp_path: Path):
    config = Path("configs/table02_sine_sim.yaml").resolve()
    result = CliRunner().invoke(app, ["validate", str(config), "--set", "design.q_lqr.2=1e15"])
    assert result.exit_code == 0, result.output
