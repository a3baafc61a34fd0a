"""Ensemble model files: validation (one line naming file and key), members by name or path."""

from __future__ import annotations

from pathlib import Path

import pytest

from npmdm_cli.calibration import registry
from npmdm_cli.config.errors import ConfigError

GOOD = "name: duo\nstatus: ensemble\nmembers: [machine, machine_h3]\nrule: a test\n"


def _write(tmp_path: Path, text: str, name: str = "duo.yaml") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _problem(path: Path, configs: Path | None = None) -> str:
    with pytest.raises(ConfigError) as exc:
        registry.load_ensemble(str(path), configs)
    assert len(exc.value.problems) == 1, exc.value.problems
    line = exc.value.problems[0]
    assert "\n" not in line and str(path) in line
    return line


def test_shipped_ensemble_of_the_hold_out_era_says_it_was_not_chosen_by_cross_validation():
    path, ens, members = registry.load_ensemble("machine_ensemble")
    assert path == registry.OVERLAYS_DIR / "machine_ensemble.yaml"
    assert [label for label, _, _ in members] == ["machine", "machine_h3"]
    assert "hold-out era" in ens.rule and "not chosen by cross-validation" in ens.rule
    assert registry.load_ensemble("machine") is None  # a single overlay


def test_members_by_relative_path_are_read_from_the_ensemble_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not the ensemble's folder
    d = tmp_path / "models"
    _write(d, "name: t45\nplant: {plant.k_atg: 90.0}\n", "machine_cv/t45.yaml")
    path = _write(
        d, "name: cv\nstatus: ensemble\nmembers: [machine_cv/t45.yaml, machine]\nrule: r\n"
    )
    _, _, members = registry.load_ensemble(str(path))
    assert [(label, f) for label, f, _ in members] == [
        ("t45", d / "machine_cv" / "t45.yaml"),
        ("machine", registry.OVERLAYS_DIR / "machine.yaml"),
    ]
    assert members[0][2].plant == {"plant.k_atg": 90.0}


@pytest.mark.parametrize(
    "text, message",
    [
        (
            GOOD.replace("[machine, machine_h3]", "[machine]"),
            "members: List should have at least 2",
        ),
        (GOOD.replace("rule: a test\n", ""), "rule"),
        (GOOD + "plant: {plant.k_atg: 1.0}\n", "plant"),
        (GOOD.replace("machine_h3]", "machine_h4]"), "did you mean 'machine_h3'"),
        (GOOD.replace("machine_h3]", "nothere.yaml]"), "members: nothere.yaml: no such overlay"),
        (GOOD.replace("machine_h3]", "machine_ensemble]"), "is an ensemble"),
        (GOOD.replace("machine_h3]", "machine]"), "given twice"),
    ],
    ids=["one member", "no rule", "stray key", "unknown", "missing file", "nested", "twice"],
)
def test_bad_ensembles_are_one_line_naming_file_and_key(tmp_path, text, message):
    line = _problem(_write(tmp_path, text))
    assert message in line, line


def test_an_ensemble_where_one_overlay_is_needed_is_refused():
    with pytest.raises(ConfigError, match="an ensemble, where a single overlay is needed"):
        registry.load("machine_ensemble")


def test_listing_names_the_members_and_the_rule():
    line = next(x for x in registry.listing() if x.startswith("machine_ensemble "))
    assert line.split()[1] == "ensemble"
    assert "members machine, machine_h3; rule: the hold-out era" in line
