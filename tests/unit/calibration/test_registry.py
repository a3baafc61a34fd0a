"""Machine models: two parts, shipped by name, what they change, where they differ."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from npmdm_cli.calibration import registry
from npmdm_cli.calibration.output import Overlay, part_of, read_overlay, write_overlay
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study.experiment import check_model_folder

ROOT = Path(__file__).resolve().parents[3]
DV = "controller_defaults.pi_sfc.feedforward_offset.1"


def _problem(path: Path) -> str:
    with pytest.raises(ConfigError) as exc:
        read_overlay(path)
    assert len(exc.value.problems) == 1, exc.value.problems
    return exc.value.problems[0]


def test_keys_are_classified_into_plant_and_implementation():
    assert part_of("plant.friction.static_N") == "plant"
    assert part_of("sensor.noise_std_m") == "plant"
    assert part_of(DV) == "implementation"
    assert part_of("dob.cutoff_rad_s") == "implementation"
    assert part_of("estimator.cutoff_hz") == "implementation"


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: m\nset:\n  plant.k_atg: 1.0\n", "set: not an overlay key"),
        (f"name: m\nplant:\n  {DV}: 300.0\n", "belong under implementation:"),
        ("name: m\nimplementation:\n  plant.k_atg: 1.0\n", "belong under plant:"),
        ("name: m\nplant: {plant.k_atg: 1.0}\nonly: {x.y: [a]}\n", "in neither plant"),
        ("name: m\nstatus: final\nplant: {plant.k_atg: 1.0}\n", "status"),
        ("name: m\nplant: [1, 2\n", "m.yaml"),
        ("- just\n- a list\n", "expected a mapping"),
    ],
)
def test_bad_overlays_are_one_line(tmp_path, text, message):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    assert message in _problem(path)


def test_shipped_models_load_and_one_is_adopted():
    models = registry.shipped()
    assert set(models) == {
        "machine", "machine_cv_ensemble", "machine_cv_h3", "machine_ensemble", "machine_h3", "thesis_simulation"
    }  # fmt: skip
    assert registry.is_ensemble(models.pop("machine_cv_ensemble"))
    assert registry.is_ensemble(
        models.pop("machine_ensemble")
    )  # tests/unit/calibration/test_ensemble.py
    status = {n: read_overlay(p).status for n, p in models.items()}
    assert status == {
        "machine": "hypothesis",
        "machine_cv_h3": "adopted",  # chosen by cross-validation (docs/machine-model.md)
        "machine_h3": "hypothesis",
        "thesis_simulation": "thesis_simulation",
    }
    machine = read_overlay(models["machine"])
    assert machine.name == "machine"  # the file name is the model's name
    assert DV in machine.implementation and "plant.friction.static_N" in machine.plant


def test_resolve_by_name_by_path_and_unknown(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not the checkout: the shipped models still resolve
    assert registry.resolve("machine") == registry.OVERLAYS_DIR / "machine.yaml"
    own = tmp_path / "mine.yaml"
    write_overlay(own, Overlay(name="mine", plant={"plant.k_atg": 90.0}), "test")
    assert registry.resolve(str(own)) == own
    with pytest.raises(ConfigError) as exc:
        registry.resolve("machne")
    (line,) = exc.value.problems
    assert "did you mean 'machine'?" in line and "machine_h3, thesis_simulation" in line
    with pytest.raises(ConfigError, match="no such overlay file"):
        registry.resolve("nothere.yaml")


def test_change_lines_group_by_part_and_name_the_replaced_value():
    ov = Overlay(
        name="m",
        plant={"plant.k_atg": 90.0, "sensor.noise_std_m": 1e-9},
        implementation={DV: 300.0, DV + "@s2": 250.0},
        only={"sensor.noise_std_m": ["s1"], DV + "@s2": ["s2"]},
    )
    before = {"plant": {"k_atg": 100.0}, "sensor": {"noise_std_m": 0.0}}
    lines = registry.change_lines(ov, "s2", before)
    assert lines == [
        "  plant (physics):",
        "    plant.k_atg = 90 (replaces 100)",
        "  implementation (controller, not physics):",
        f"    {DV} = 250",
    ]
    assert "    sensor.noise_std_m = 1e-09 (replaces 0)" in registry.change_lines(ov, "s1", before)
    marked = registry.change_lines(ov, "s1", before, {"plant.k_atg"})
    assert "    plant.k_atg = 90 (replaces 100) (overridden by --set)" in marked


def _setup(**kw) -> dict:
    cfg = {"duration_s": 0.01, "controllers": ["pi_sfc"], "reference": {"kind": "constant"}}
    for k, v in kw.items():
        section, _, key = k.partition("__")
        if key:
            cfg.setdefault(section, {})[key] = v
        else:
            cfg[section] = v
    return registry.setup_of(ExperimentConfig.model_validate(cfg), cfg)


def test_setup_warnings_name_each_difference():
    ov = Overlay(
        name="m",
        plant={"plant.k_atg": 90.0},
        fitted_under={
            "dob.kind": ["classical"],
            "sensor.noise_std_m": [0.0],
            "sample_time_s": [1e-4],
            "plant.parameters": ["table10"],
        },
    )
    assert registry.setup_warnings(ov, "c", _setup(dob__kind="classical")) == []
    lines = registry.setup_warnings(ov, "c", _setup(sensor__noise_std_m=1e-9, sample_time_s=2e-4))
    assert len(lines) == 3, lines
    assert any("dob.kind 'none'" in x and "fitted under 'classical'" in x for x in lines)
    assert any("sensor.noise_std_m 1e-09" in x for x in lines)
    assert any("sample_time_s 0.0002" in x for x in lines)
    # a model that sets the noise level itself is not warned about it
    noisy = ov.model_copy(update={"plant": {"sensor.noise_std_m": 5e-10}})
    assert (
        registry.setup_warnings(noisy, "c", _setup(dob__kind="classical", sensor__noise_std_m=1e-9))
        == []
    )


def test_machine_fitted_under_matches_its_calibration():
    from npmdm_cli.calibration.config import load_calibration

    path = ROOT / "configs" / "calibration" / "machine.yaml"
    cfg, _ = load_calibration(path)
    got = registry.fitted_under(cfg, path)
    assert got == read_overlay(registry.resolve("machine")).fitted_under
    assert got["dob.kind"] == ["classical"] and "sensor.noise_std_m" not in got  # fitted


def test_a_folder_of_another_model_is_refused(tmp_path):
    check_model_folder(tmp_path, "machine")  # empty: fine
    (tmp_path / "manifest.json").write_text(json.dumps({"experiment": "e"}))  # older: nominal
    check_model_folder(tmp_path, "nominal")
    with pytest.raises(ConfigError, match="holds the results of model 'nominal'"):
        check_model_folder(tmp_path, "machine")
    (tmp_path / "manifest.json").write_text(json.dumps({"model": {"name": "machine"}}))
    check_model_folder(tmp_path, "machine")
    with pytest.raises(ConfigError, match="holds the results of model 'machine'"):
        check_model_folder(tmp_path, "nominal")


def test_listing_has_one_line_per_model():
    lines = registry.listing()
    assert len(lines) == len(registry.shipped())
    machine = next(x for x in lines if x.startswith("machine "))
    assert "hypothesis" in machine and "train median x1.08" in machine and "holdout" in machine
    cv = next(x for x in lines if x.startswith("machine_cv_h3 "))
    assert "adopted" in cv and "cross-validated on t1617,t67: adaptive x1.19" in cv
    assert "Tables 4, 5, 6, 7, 8, 9" in machine


def test_the_overlay_goes_under_the_results_folder_unless_the_config_names_a_place(tmp_path):
    from npmdm_cli.calibration.config import load_calibration, overlay_path

    cfg, _ = load_calibration(ROOT / "configs" / "calibration" / "machine.yaml")
    source = tmp_path / "elsewhere" / "fit.yaml"
    named = overlay_path(cfg, source, tmp_path / "results")
    assert named == source.parent / "../machine/machine.yaml"  # where the config names it
    default = overlay_path(cfg.model_copy(update={"overlay": None}), source, tmp_path / "r")
    assert default == tmp_path / "r" / "machine" / "machine.yaml"  # never beside the config
    # the committed config names the shipped file
    shipped = overlay_path(cfg, ROOT / "configs" / "calibration" / "machine.yaml", tmp_path)
    assert shipped.resolve() == registry.OVERLAYS_DIR / "machine.yaml"


def test_calibrate_writes_both_parts_and_keeps_an_adopted_status(workdir):
    """The fitted overlay: keys sorted into their parts, fitted_on and fitted_under from the
    training experiment; a re-fit of an adopted model stays adopted."""
    from npmdm_cli.calibration.config import load_calibration, overlay_path
    from npmdm_cli.calibration.fitted import write_fitted_overlay

    text = (workdir / "tiny.yaml").read_text() + "fixed:\n  estimator.cutoff_hz: 900.0\n"
    (workdir / "tiny.yaml").write_text(text)
    cfg, _ = load_calibration(workdir / "tiny.yaml")
    where = overlay_path(cfg, workdir / "tiny.yaml", workdir / "results")

    def write():
        return write_fitted_overlay(
            cfg, workdir / "tiny.yaml", workdir / "results", values={"sensor.noise_std_m": 6e-10},
            objective=0.5, scores={"train": {"n": 6}}, path=where,
        )  # fmt: skip

    path = write()
    ov = read_overlay(path)
    assert ov.plant == {"sensor.noise_std_m": 6e-10}
    assert ov.implementation == {"estimator.cutoff_hz": 900.0}
    assert ov.status == "thesis_simulation" and ov.scores == {"train": {"n": 6}}
    assert ov.fitted_on.training == ["tiny_noise.yaml: Tables 3 (old_mrac, new_mrac, dfmrac)"]
    assert ov.fitted_under["dob.kind"] == ["none"] and "sensor.noise_std_m" not in ov.fitted_under
    path.write_text(path.read_text().replace("status: thesis_simulation", "status: adopted"))
    write()
    assert read_overlay(path).status == "adopted"
