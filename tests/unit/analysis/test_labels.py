"""Swept keys as table headers with units (report/labels.py), and where the report uses them."""

from __future__ import annotations

import pandas as pd
import pytest

from npmdm_cli.analysis.labels import key_label, row_header
from npmdm_cli.report.tables import frame_table


@pytest.mark.parametrize(
    ("key", "label"),
    [
        ("reference.frequency_hz", "frequency (Hz)"),
        ("reference.amplitude_m", "amplitude (m)"),
        ("sensor.noise_std_m", "noise std (m)"),
        ("reference.velocity_m_s", "velocity (m/s)"),
        ("dob.cutoff_rad_s", "cutoff (rad/s)"),
        ("plant.stiffness_N_per_m", "stiffness (N/m)"),
        ("plant.damping_N_s_per_m", "damping (N s/m)"),
        ("plant.mass_kg", "mass (kg)"),
        ("duration_s", "duration (s)"),
        ("dob.kind", "dob kind"),
        ("plant.k_atg", "plant k_atg"),
    ],
)
def test_key_label_names_quantity_and_unit(key, label):
    assert key_label(key) == label


def test_row_header_names_the_quantity_or_controller():
    assert row_header("reference.height_m") == "height"
    assert row_header("") == "controller"


def test_frame_table_headers_carry_units():
    table = pd.DataFrame(
        {"dfmrac": [1.0, 2.0]},
        index=pd.Index([0.5, 5.0], name="reference.frequency_hz"),
    )
    header, rows = frame_table(table)
    assert header == ["frequency (Hz)", "dfmrac"]
    assert rows[0][0] == "0.5"
