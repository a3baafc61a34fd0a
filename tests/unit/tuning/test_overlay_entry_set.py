"""``--set controllers.N=PRESET`` with ``--controller-overlay``: the user's entry replaces
entry N before the overlay, which then tunes it when the preset is the overlay's (as for a
whole-list ``--set controllers=[...]``); a deeper ``--set controllers.N.KEY`` still wins."""

from __future__ import annotations

import pytest
import yaml

from npmdm_cli.calibration.run_setup import tuned_experiment
from npmdm_cli.config.errors import ConfigError

TUNED = {"preset": "dfmrac", "gains": [2.0] * 5}


@pytest.fixture
def overlay(tmp_path):
    path = tmp_path / "o.yaml"
    path.write_text(yaml.safe_dump({"name": "o", "controller": TUNED}))
    return path


def test_an_entry_set_to_the_overlays_preset_is_tuned(overlay):
    raw = {"controllers": ["pi_sfc", "new_mrac"]}
    _, sets, _ = tuned_experiment(raw, ["controllers.1=dfmrac", "seed=3"], 0, overlay)
    assert raw["controllers"] == ["pi_sfc", TUNED]
    assert sets == ["seed=3"]


def test_an_entry_set_by_a_negative_index_and_as_a_mapping(overlay):
    raw = {"controllers": ["pi_sfc", "dfmrac"]}
    user = ["controllers.-1={preset: dfmrac, name: mine}"]
    _, sets, _ = tuned_experiment(raw, ["plant.k_atg=50", *user], 1, overlay)
    assert raw["controllers"] == ["pi_sfc", {**TUNED, "name": "mine"}]
    assert sets == ["plant.k_atg=50"]


def test_an_entry_set_to_another_preset_is_not_tuned(overlay):
    raw = {"controllers": ["dfmrac", "dfmrac"]}
    tuned_experiment(raw, ["controllers.0=pi_sfc"], 0, overlay)
    assert raw["controllers"] == ["pi_sfc", TUNED]
    with pytest.raises(ConfigError, match="runs no dfmrac controller"):
        tuned_experiment({"controllers": ["dfmrac"]}, ["controllers.0=pi_sfc"], 0, overlay)


def test_a_key_inside_an_entry_is_set_after_the_overlay(overlay):
    raw = {"controllers": ["dfmrac"]}
    _, sets, _ = tuned_experiment(raw, ["controllers.0.gains=[1,1,1,1,1]"], 0, overlay)
    assert raw["controllers"] == [TUNED]
    assert sets == ["controllers.0.gains=[1,1,1,1,1]"]
