"""Row headers carry their units, swept keys read as quantities, every table and figure
states its metric window (synthetic Table 4 experiment: amplitudes printed in µm)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from npmdm_cli.analysis.labels import column_name, metric_label, printed_scale, row_header
from npmdm_cli.analysis.metrics import METRIC_COLUMNS
from npmdm_cli.published.compare import table_row_headers
from npmdm_cli.report.pages import report_experiment
from npmdm_cli.report.tables import window_span

AMPLITUDES = [5e-8, 1e-7, 5e-7]  # Table 4 prints them as 0.05, 0.1, 0.5 (µm)
PRESETS = ["pi_sfc", "dfmrac"]


def _table04(root: Path, window=(1.0, None)) -> Path:
    d = root / "sine"
    d.mkdir(parents=True)
    rows = []
    for i, a in enumerate(AMPLITUDES):
        for c in PRESETS:
            row = {"run_key": f"k{i}{c}", "controller": c, "preset": c, "status": "ok"}
            row.update(reason="", **{"reference.amplitude_m": a})
            row.update({m: 3.0 + i for m in METRIC_COLUMNS})
            rows.append(row)
    pd.DataFrame(rows).to_csv(d / "runs.csv", index=False)
    manifest = {"experiment": "sine", "table": "4", "sweep_keys": ["reference.amplitude_m"]}
    manifest.update(controllers=PRESETS, resolved_config={"metrics": {"window_s": list(window)}})
    (d / "manifest.json").write_text(json.dumps(manifest))
    return d


@pytest.mark.parametrize(
    ("table", "header"),
    [(2, "controller"), (4, "amplitude (µm)"), (6, "frequency (Hz)"), (14, "amplitude"),
     (16, "height"), (18, "v max (mm/s)")],
)  # fmt: skip
def test_published_row_headers_carry_the_printed_unit(table, header):
    assert table_row_headers()[table] == header


def test_labels():
    assert printed_scale(["0.05", "5000"], [5e-8, 5e-3]) == 1e-6
    assert printed_scale(["1", "2"], [1e-3, 2.1e-3]) is None  # no common power of 1000
    assert row_header("reference.frequency_hz", 1.0) == "frequency (Hz)"
    assert column_name("v max (mm/s)") == "v_max_mm_s"
    assert metric_label("rmse_nm") == "RMSE (nm)"
    assert window_span((1.0, None)) == "t \u2265 1 s"


def test_thesis_table_rows_have_units_and_windows(tmp_path):
    d = _table04(tmp_path)
    report_experiment(d)
    csv = (d / "tables" / "table04_max_error.csv").read_text().splitlines()
    assert csv[0].startswith("amplitude_um,PI-SFC,")  # machine-readable, with its unit
    assert pd.read_csv(d / "tables" / "table04_max_error.csv", index_col=0).index.name == (
        "amplitude_um"
    )
    md = (d / "report.md").read_text()
    simulated = md.split("## Simulated against published")[1]
    assert "| amplitude (µm) | PI-SFC |" in simulated
    assert "*Table 4: max error (nm), simulated; metric window: t from 1 s" in simulated
    assert "| amplitude |" not in md and "(rmse, nm)" not in md
    assert "row_value" not in md and "| rmse_nm |" not in md and "max_error_nm:" not in md
    assert "| table | amplitude (µm) | controller | metric |" in simulated
    assert "| amplitude (m) as run |" in simulated  # the SI value the run set
    # figure captions state the window
    for caption in ("simulated vs thesis", "max error and RMSE"):
        assert f"sine: {caption}; metric window: t from 1 s to the end of the run" in md
    # tables/README.md states the window and units of every CSV
    readme = (d / "tables" / "README.md").read_text()
    assert "metric window: t from 1 s to the end of the run" in readme
    assert "`table04_max_error.csv` | Table 4: max error (nm), simulated" in readme
    assert "`rmse_nm.csv` | RMSE (nm)" in readme


def test_another_window_is_stated(tmp_path):
    d = _table04(tmp_path, window=(0.0, 3.0))
    report_experiment(d)
    assert "metric window: t from 0 s to 3 s" in (d / "tables" / "README.md").read_text()
    assert "max error and RMSE; metric window: t from 0 s to 3 s" in (d / "report.md").read_text()


def test_figure_titles_state_the_window(tmp_path):
    from npmdm_cli.report.pages import report_stages

    d = _table04(tmp_path)
    tasks, _ = report_stages(d)
    titles = [t.args[2] if t.fn.__name__ == "errors_plot" else t.args[3] for t in tasks]
    assert titles[0] == "sine: max error and RMSE; metric window t \u2265 1 s"
    assert titles[1] == "sine (metric window t \u2265 1 s)"  # published.png's suptitle head


def test_provenance_names_an_installed_package_instead_of_an_unknown_revision() -> None:
    from npmdm_cli.report.experiment_page import provenance
    from npmdm_cli.study.experiment import INSTALLED

    base = {"npmdm": "0.1.0", "started": "s", "finished": "f"}
    line = provenance({**base, "git_revision": "0123456789abcdef", "git_dirty": True})
    assert "git 0123456789ab (dirty)" in line
    line = provenance({**base, "git_revision": None, "code_source": INSTALLED})
    assert INSTALLED in line and "unknown" not in line
    assert "git unknown" in provenance(base)  # a manifest from before code_source
