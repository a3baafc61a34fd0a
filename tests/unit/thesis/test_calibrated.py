"""Overlays: --set round trip, and ``reproduce --model`` beside the nominal."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from npmdm_cli.calibration.output import Overlay, overlay_sets, write_overlay
from npmdm_cli.calibration.registry import resolve as resolve_overlay
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import apply_override, parse_set_option

#: The tiny experiment shared with the calibration tests.
EXPERIMENT = (Path(__file__).resolve().parents[2] / "data" / "tiny_noise.yaml").read_text()


def test_overlay_sets_round_trip_exactly(tmp_path):
    values = {
        "sensor.noise_std_m": 5.123456789012345e-10,
        "plant.k_atg": 123.456,
        "sensor.delay_samples": 2,
    }
    path = tmp_path / "m.yaml"
    write_overlay(path, Overlay(name="m", objective=0.5, plant=values), "header")
    raw: dict = {}
    for item in overlay_sets(path):
        apply_override(raw, *parse_set_option(item))
    assert raw == {"sensor": {"noise_std_m": values["sensor.noise_std_m"], "delay_samples": 2},
                   "plant": {"k_atg": 123.456}}  # fmt: skip


def test_unknown_model_is_one_line(tmp_path):
    (tmp_path / "machine").mkdir()
    (tmp_path / "machine" / "my_fit.yaml").write_text("name: my_fit\nplant: {}\n")
    assert resolve_overlay("my_fit", tmp_path) == tmp_path / "machine" / "my_fit.yaml"
    with pytest.raises(ConfigError) as exc:
        resolve_overlay("my_fti", tmp_path)
    assert len(exc.value.problems) == 1 and "did you mean 'my_fit'" in exc.value.problems[0]


def test_reproduce_with_model_side_by_side(tmp_path):
    from npmdm_cli.thesis.reproduce import reproduce

    configs = tmp_path / "configs"
    (configs / "machine").mkdir(parents=True)
    (configs / "table03_noise_sim.yaml").write_text(
        EXPERIMENT.replace("tiny_noise", "table03_noise_sim")
    )
    write_overlay(configs / "machine" / "quiet.yaml",
                  Overlay(name="quiet", plant={"sensor.noise_std_m": 2.0e-10}), "test")  # fmt: skip
    code = reproduce(configs, tmp_path / "results", jobs=1, model="quiet", echo=lambda s: None)
    assert code == 0
    comp = pd.read_csv(tmp_path / "results" / "models" / "comparison.csv")
    assert set(comp["model"]) == {"nominal", "quiet"}
    piv = comp[comp["metric"] == "rmse_nm"].pivot_table(
        index="controller", columns="model", values="simulated"
    )
    assert (piv["quiet"] < 0.5 * piv["nominal"]).all()  # 0.2 nm against 1 nm of noise
    assert (piv.index == sorted(["old_mrac", "new_mrac", "dfmrac"])).all()
    claims = pd.read_csv(tmp_path / "results" / "models" / "claims.csv")
    assert set(claims["model"]) == {"nominal", "quiet"}
    assert (tmp_path / "results" / "models" / "quiet" / "table03_noise_sim" / "runs.csv").is_file()
    # the wide forms: one row per published cell / claim, a column pair per model
    wide = pd.read_csv(tmp_path / "results" / "models" / "side_by_side.csv")
    assert len(wide) == len(comp) // 2
    assert {"published", "simulated_nominal", "ratio_nominal", "simulated_quiet",
            "ratio_quiet"} <= set(wide.columns)  # fmt: skip
    rms = wide[wide["metric"] == "rmse_nm"].set_index("controller")
    assert (rms["simulated_quiet"] < 0.5 * rms["simulated_nominal"]).all()
    pd.testing.assert_series_equal(
        rms["ratio_quiet"], rms["simulated_quiet"] / rms["published"], check_names=False
    )
    wclaims = pd.read_csv(tmp_path / "results" / "models" / "claims_side_by_side.csv")
    assert {"holds_nominal", "holds_quiet"} <= set(wclaims.columns)
    assert len(wclaims) == len(claims) // 2
    # the catalogue report puts both side by side, with the overlay figure
    report = (tmp_path / "results" / "report.md").read_text()
    assert "Nominal and calibrated (quiet) side by side" in report
    assert (tmp_path / "results" / "models" / "plots" / "table03_noise_sim.png").stat().st_size


def test_only_scopes_a_parameter_to_its_experiments():
    """thesis_simulation: the noise level is not set in the noise-free Table 2 config."""
    from pathlib import Path

    from npmdm_cli.calibration.config import load_calibration
    from npmdm_cli.calibration.objective import Evaluator

    path = (
        Path(__file__).resolve().parents[3] / "configs" / "calibration" / "thesis_simulation.yaml"
    )
    cfg, _ = load_calibration(path)
    ev = Evaluator(cfg, path, Path("/nonexistent-scratch"))
    values = {"sensor.noise_std_m": 7e-10, "plant.k_atg": 90.0, "dob.cutoff_rad_s": 800.0}
    got = {p.label: sorted(ev.values_for(p, values)) for p in ev.train}
    assert got["table02_sine_sim"] == ["plant.k_atg"]
    assert got["snr_dob_fig60"] == sorted(values)
    assert [len(p.cells) for p in ev.train] == [6, 6, 4, 4]


def test_wide_forms_and_counts_without_simulation():
    """wide_comparison keeps one row per cell (first run of a swept extra key), claims_held
    counts only evaluated claims, median_abs_log10 skips non-finite ratios."""
    import numpy as np

    from npmdm_cli.published.evaluation import claims_held
    from npmdm_cli.thesis.calibrated import median_abs_log10, wide_claims, wide_comparison

    cell = {"experiment": "e", "table": 9, "row": "1", "controller": "pi_sfc", "metric": "rmse_nm"}
    long = pd.DataFrame(
        [
            {**cell, "model": "nominal", "published": 10.0, "simulated": 1.0, "ratio": 0.1},
            {**cell, "model": "m", "published": 10.0, "simulated": 20.0, "ratio": 2.0},
            {**cell, "model": "m", "published": 10.0, "simulated": 99.0, "ratio": 9.9},
        ]
    )
    wide = wide_comparison(long, ["nominal", "m"])
    assert len(wide) == 1
    assert wide.loc[0, ["simulated_nominal", "ratio_m"]].tolist() == [1.0, 2.0]
    claims = pd.DataFrame(
        {"model": ["nominal"] * 3 + ["m"] * 3, "claim": list("abc") * 2, "source": "s",
         "published": 1.0, "criterion": "c", "simulated": 0.0,
         "holds": [True, False, np.nan, True, True, np.nan]}
    )  # fmt: skip
    wc = wide_claims(claims, ["nominal", "m"])
    assert claims_held(wc, "holds_nominal") == (1, 2)
    assert claims_held(wc, "holds_m") == (2, 2)
    assert median_abs_log10(pd.Series([10.0, 0.01, np.nan, -1.0])) == 1.5
