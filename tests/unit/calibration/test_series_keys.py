"""A value per test series: tagged keys ``PATH@TAG`` (the machine model), and the hold-out split
by table group (``reproduce --model``'s summary, the calibration's ``per_table``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from calibration_helpers import calibration_yaml

from npmdm_cli.calibration.config import load_calibration
from npmdm_cli.calibration.output import Overlay, overlay_sets, summary, write_overlay
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import scoped_values

ROOT = Path(__file__).resolve().parents[3]
MACHINE = ROOT / "configs" / "calibration" / "machine.yaml"
DV = "controller_defaults.pi_sfc.feedforward_offset.1"
DV_OLD = "controller_defaults.old_mrac_machine.feedforward_offset.1"
T67, T89 = "table06_07_sine_frequency_100nm", "table08_09_sine_frequency_1mm"


def test_scoped_values_tagged_key_replaces_the_plain_one_in_its_configs():
    values = {"a.b": 1.0, "a.b@s2": 2.0, "n": 3.0, "m": 4.0}
    only = {"a.b@s2": ["s2"], "m": ["s1"]}
    assert scoped_values(values, only, "s1") == {"a.b": 1.0, "n": 3.0, "m": 4.0}
    assert scoped_values(values, only, "s2") == {"a.b": 2.0, "n": 3.0}
    # hold-out plans: every plain key, tagged keys still by config
    assert scoped_values(values, only, "s2", scope_plain=False) == {"a.b": 2.0, "n": 3.0, "m": 4.0}
    # no config (a plain `npmdm run --set` of the whole overlay): the plain keys only
    assert scoped_values(values, only, None) == {"a.b": 1.0, "n": 3.0, "m": 4.0}


def test_machine_config_gives_the_t89_series_its_own_dv():
    from npmdm_cli.calibration.objective import Evaluator

    cfg, _ = load_calibration(MACHINE)
    assert cfg.fixed["plant.lugre.sigma1_N_s_per_m"] == pytest.approx(393.09, rel=1e-4)
    assert (
        cfg.parameters["plant.friction.static_N"].bounds[0] == cfg.fixed["plant.friction.coulomb_N"]
    )
    ev = Evaluator(cfg, MACHINE, Path("/nonexistent-scratch"))
    values = {k: float(i) for i, k in enumerate(cfg.parameters)}
    got = {p.label: ev.values_for(p, values) for p in ev.train}
    assert [got[s][DV] for s in ("sine_sweep", T67, T89)] == [
        values[DV],
        values[DV],
        values[DV + "@t89"],
    ]
    assert got[T89][DV_OLD] == values[DV_OLD + "@t89"]
    assert all("@" not in k for v in got.values() for k in v)
    # the training cells of protocol machine
    assert sum(len(p.cells) for p in ev.train) == 108
    ho = {p.path.stem: ev.values_for(p, values) for p in ev.holdout_plans()}
    assert ho[T89][DV] == values[DV + "@t89"]
    assert ho["table18_19_velocity_sweep"][DV] == values[DV]


@pytest.mark.parametrize(
    "params, message",
    [
        (f"\n  {DV}@x: {{bounds: [0, 1]}}", "needs `only:`"),
        (
            f"\n  {DV}@x: {{bounds: [0, 1], only: [tiny_noise.yaml]}}"
            f"\n  {DV}@y: {{bounds: [0, 1], only: [tiny_noise.yaml]}}",
            "has two values in",
        ),
        ("\n  plant.k_atgg@x: {bounds: [1, 2], only: [tiny_noise.yaml]}", "unknown key 'k_atgg'"),
    ],
)
def test_bad_tagged_keys_are_one_line(tmp_path, params, message):
    path = tmp_path / "c.yaml"
    path.write_text(calibration_yaml(parameters=params))
    with pytest.raises(ConfigError) as exc:
        load_calibration(path)
    assert len(exc.value.problems) == 1 and message in exc.value.problems[0]


def test_overlay_with_tagged_key_sets_the_series_value(tmp_path):
    path = tmp_path / "m.yaml"
    ov = Overlay(
        name="m", implementation={DV: 200.0, DV + "@t89": 250.0}, only={DV + "@t89": [T89]}
    )
    write_overlay(path, ov, "test")
    assert overlay_sets(path, T89) == [f"{DV}=250.0"]
    assert overlay_sets(path, "sine_sweep") == [f"{DV}=200.0"]
    assert overlay_sets(path) == [f"{DV}=200.0"]


@pytest.mark.parametrize("model", ["machine", "machine_h3"])
def test_machine_overlays_load(model):
    from npmdm_cli.calibration.registry import resolve

    path = resolve(model)
    t89 = dict(i.split("=", 1) for i in overlay_sets(path, T89))
    t18 = dict(i.split("=", 1) for i in overlay_sets(path, "table18_19_velocity_sweep"))
    assert t89[DV] != t18[DV]  # a value per series
    assert t89["plant.friction_model"] == "'lugre'"
    h3 = "controller_defaults.dfmrac.feedforward_offset.0"
    assert (h3 in t18) == (model == "machine_h3")


def test_group_errors_split_the_holdout_by_table_group():
    from npmdm_cli.thesis.calibrated import group_errors

    wide = pd.DataFrame(
        {
            "table": [4, 4, 8, 9, 18, 2],
            "controller": ["pi_sfc", "dfmrac", "dfmrac", "new_mrac", "pi_sfc", "dfmrac"],
            "ratio_m": [10.0, 2.0, 0.1, 1.0, 100.0, 1000.0],
        }
    )
    g = group_errors(wide, "ratio_m").set_index("group")
    assert g["n"].tolist() == [1, 1, 2, 1]
    assert g.loc["adaptive columns, Tables 8/9", "worst_abs_log10"] == pytest.approx(1.0)
    assert g.loc["adaptive columns, Tables 8/9", "median_abs_log10"] == pytest.approx(0.5)
    assert g.loc["Tables 14-19", "median_abs_log10"] == pytest.approx(2.0)


def test_summary_per_table():
    cells = pd.DataFrame(
        {
            "table": [4, 4, 18],
            "split": ["train", "holdout", "holdout"],
            "ratio": [10.0, 1.0, np.nan],
        }
    )
    s = summary(cells, (4,))
    assert s["per_table"]["4"]["train"]["median_abs_log10"] == pytest.approx(1.0)
    assert s["per_table"]["18"]["holdout"]["n_missing"] == 1
