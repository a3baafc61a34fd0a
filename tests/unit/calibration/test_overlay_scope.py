"""An overlay's keys fitted with ``only:`` stay in the experiments they were fitted on."""

from __future__ import annotations

from pathlib import Path

from npmdm_cli.calibration.output import overlay_sets, read_overlay

ROOT = Path(__file__).resolve().parents[3]
THESIS_SIM = ROOT / "configs" / "machine" / "thesis_simulation.yaml"


def _keys(items: list[str]) -> set[str]:
    return {i.split("=", 1)[0] for i in items}


def test_scoped_keys_only_reach_their_configs():
    # Table 2 is noise-free in the thesis: the fitted 3.8 nm noise must not reach it
    assert "sensor.noise_std_m" not in _keys(overlay_sets(THESIS_SIM, "table02_sine_sim"))
    assert "dob.cutoff_rad_s" not in _keys(overlay_sets(THESIS_SIM, "table03_noise_sim"))
    fig60 = _keys(overlay_sets(THESIS_SIM, "snr_dob_fig60"))
    assert {"sensor.noise_std_m", "dob.cutoff_rad_s", "plant.k_atg"} <= fig60
    # unscoped keys reach every config, and without a config name everything applies
    assert "plant.k_atg" in _keys(overlay_sets(THESIS_SIM, "table02_sine_sim"))
    assert _keys(overlay_sets(THESIS_SIM)) == set(read_overlay(THESIS_SIM).values)


def test_overlay_without_only_applies_everywhere(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("name: m\nplant:\n  sensor.noise_std_m: 5.0e-10\n")
    assert overlay_sets(p, "table02_sine_sim") == ["sensor.noise_std_m=5e-10"]
