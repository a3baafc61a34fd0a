"""A controller overlay replaces its preset's entries (keeping their other keys) and sets
its experiment paths; reproduce applies it to the experiments that run the preset."""

from __future__ import annotations

import pytest
import yaml

from npmdm_cli.config.controller_overlay import (
    ControllerOverlay,
    apply_controller_overlay,
    read_controller_overlay,
)
from npmdm_cli.config.errors import ConfigError


def test_apply_replaces_the_preset_entries_only(tmp_path):
    ov = ControllerOverlay(
        name="t", controller={"preset": "dfmrac", "gains": [1.0, 2.0, 3.0, 4.0, 5.0]},
        experiment={"dob.cutoff_rad_s": 800.0},
    )  # fmt: skip
    raw = {
        "controllers": ["pi_sfc", "dfmrac", {"preset": "dfmrac", "label": "mine"}],
        "dob": {"kind": "classical", "cutoff_rad_s": 1000.0},
    }
    lines = apply_controller_overlay(raw, ov, tmp_path / "t.yaml")
    assert raw["controllers"][0] == "pi_sfc"
    assert raw["controllers"][1] == {"preset": "dfmrac", "gains": [1.0, 2.0, 3.0, 4.0, 5.0]}
    assert raw["controllers"][2]["label"] == "mine" and raw["controllers"][2]["gains"][4] == 5.0
    assert raw["dob"] == {"kind": "classical", "cutoff_rad_s": 800.0}
    assert lines[0] == "controller overlay t (tuned): dfmrac gains"


def test_bad_overlays_are_one_line(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        read_controller_overlay(tmp_path / "none.yaml")
    (tmp_path / "o.yaml").write_text(yaml.safe_dump({"name": "o", "controller": {"gains": [1]}}))
    with pytest.raises(ConfigError, match="needs its preset"):
        read_controller_overlay(tmp_path / "o.yaml")
    (tmp_path / "o.yaml").write_text(yaml.safe_dump({"name": "o", "controler": {}}))
    with pytest.raises(ConfigError) as exc:
        read_controller_overlay(tmp_path / "o.yaml")
    assert len(exc.value.problems) == 1
    ov = ControllerOverlay(name="o", controller={"preset": "dfmrac"})
    with pytest.raises(ConfigError, match="runs no dfmrac controller"):
        apply_controller_overlay({"controllers": ["pi_sfc"]}, ov, tmp_path / "o.yaml")


def test_reproduce_applies_the_overlay_to_the_experiments_with_its_preset(tmp_path):
    from npmdm_cli.thesis.reproduce import _apply_controller_overlay

    ov = {"name": "o", "controller": {"preset": "dfmrac", "gains": [1.0] * 5}}
    (tmp_path / "o.yaml").write_text(yaml.safe_dump(ov))
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    loaded = {a: ({"controllers": ["pi_sfc", "dfmrac"]}, {}), b: ({"controllers": ["pi_sfc"]}, {})}
    said = []
    _apply_controller_overlay(tmp_path / "o.yaml", [a, b], loaded, said.append)
    assert loaded[a][0]["controllers"][1] == ov["controller"]
    assert loaded[b][0]["controllers"] == ["pi_sfc"]
    assert said == [
        "controller overlay o (tuned): dfmrac tuned in 1 of 2 experiments "
        "(not judged against the thesis's tables)"
    ]
    with pytest.raises(ConfigError, match="no experiment selected runs dfmrac"):
        _apply_controller_overlay(tmp_path / "o.yaml", [b], loaded, said.append)


def test_a_whole_controllers_set_is_applied_before_the_overlay(tmp_path):
    """``--set controllers=[...]`` picks the list; the overlay then tunes its entries (it
    replaced the tuned entry after the overlay, so Table 12's gains ran)."""
    from npmdm_cli.calibration.run_setup import tuned_experiment

    ov = {"name": "o", "controller": {"preset": "dfmrac", "gains": [2.0] * 5}}
    (tmp_path / "o.yaml").write_text(yaml.safe_dump(ov))
    raw = {"controllers": ["pi_sfc", "new_mrac", "dfmrac"]}
    user = ['controllers=["dfmrac"]', "duration_s=1.0"]
    _, sets, _ = tuned_experiment(raw, ["plant.x=1", *user], 1, tmp_path / "o.yaml")
    assert raw["controllers"] == [ov["controller"]]
    assert sets == ["plant.x=1", "duration_s=1.0"]
    raw = {"controllers": ["dfmrac"]}
    _, sets, _ = tuned_experiment(raw, None, 0, tmp_path / "o.yaml")
    assert sets is None and raw["controllers"] == [ov["controller"]]


@pytest.mark.parametrize(("flag", "what"), [("do_check", "checked against"),
                                            ("update_expected", "written into")])  # fmt: skip
def test_reproduce_refuses_to_check_or_update_the_expectation_with_a_tuned_controller(
    tmp_path, flag, what
):
    """A tuned controller's experiments are not judged: --update-expected would drop their
    rows from the catalogue's expectation, --check would compare nothing."""
    from npmdm_cli.thesis.reproduce import reproduce

    with pytest.raises(ConfigError, match=f"a tuned run cannot be {what} the catalogue"):
        reproduce(None, tmp_path / "r", controller_overlay=tmp_path / "o.yaml", **{flag: True})
    assert not (tmp_path / "r").exists()
