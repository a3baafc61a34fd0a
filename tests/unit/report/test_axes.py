"""Axis conventions of the report's figures (npmdm_cli.report.plots) and the figure cache."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from npmdm_cli.report import axes as A  # noqa: E402
from npmdm_cli.report import plots as P  # noqa: E402


@pytest.mark.parametrize(
    "key,values,label,scale",
    [
        ("reference.amplitude_m", [5e-8, 5e-3], "amplitude (µm)", 1e6),
        ("reference.height_m", [1e-3, 1e-2], "height (mm)", 1e3),
        ("reference.frequency_hz", [0.25, 2.0], "frequency (Hz)", 1.0),
        ("reference.v_max_m_s", [1e-3, 5e-3], "v max (mm/s)", 1e3),
        ("dob.kind", ["snr"], "dob.kind", 1.0),
    ],
)
def test_axis_quantity_names_the_swept_quantity_and_unit(key, values, label, scale):
    assert A.axis_quantity(key, values) == (label, scale)


def _labels(lo, hi):
    fig, ax = plt.subplots()
    ax.set_yscale("log")
    ax.set_ylim(lo, hi)
    A.decade_ticks(ax.yaxis, lo, hi)
    fig.canvas.draw()
    out = [
        t.get_text()
        for t in ax.get_yticklabels()
        if t.get_text() and lo <= t.get_position()[1] <= hi
    ]
    minor = [t.get_text() for t in ax.yaxis.get_minorticklabels() if t.get_text()]
    plt.close(fig)
    return out, minor


def test_decade_ticks_are_plain_numbers():
    labels, minor = _labels(0.05, 5000)
    assert labels == ["0.1", "1", "10", "100", "1000"]
    assert minor == []  # no "9×10⁰"


def test_narrow_log_axis_gets_1_2_5_ticks_and_wide_one_powers():
    labels, _ = _labels(3.5, 11)
    assert labels == ["5", "10"]
    labels, _ = _labels(1e-16, 1e-4)
    assert labels[0] == "10⁻¹⁶" and labels[-1] == "10⁻⁴"
    assert all(s.startswith("10") for s in labels)


def test_coinciding_columns_are_found_and_labelled():
    t = pd.DataFrame(
        {"new_mrac": [1.0, 2.0], "mrac_un": [1.0, 2.0], "dfmrac": [3.0, 4.0], "x": [3.0, 4.0001]}
    )
    same = P.identical_to(t)
    assert same == {"mrac_un": "new_mrac", "x": "dfmrac"}
    assert P.coincide_label("mrac_un", t, same) == "mrac_un (= new_mrac)"
    assert P.coincide_label("x", t, same).startswith("x (≈ dfmrac")
    assert P.coincide_label("dfmrac", t, same) == "dfmrac"


def _square(path, value):
    fig, ax = plt.subplots(figsize=(1, 1))
    ax.plot([0, 1], [0, value])
    fig.savefig(path)
    plt.close(fig)
    calls.append(value)


calls: list[float] = []


def test_figure_is_redrawn_only_when_its_inputs_change(tmp_path):
    calls.clear()
    png = tmp_path / "plots" / "f.png"
    png.parent.mkdir()

    def task(v):
        return P.Task([png], {"v": v}, _square, (png, v))

    assert P.run_tasks([task(1.0)]) == 1
    assert P.run_tasks([task(1.0)]) == 0  # same inputs: kept
    assert P.run_tasks([task(2.0)]) == 1  # changed inputs: redrawn
    png.unlink()
    assert P.run_tasks([task(2.0)]) == 1  # missing output: redrawn
    assert calls == [1.0, 2.0, 2.0]
    assert (tmp_path / "plots" / ".hash" / "f.png.hash").is_file()


def test_parallel_rendering_writes_every_figure(tmp_path):
    pngs = [tmp_path / f"f{i}.png" for i in range(3)]
    tasks = [P.Task([p], {"i": i}, _square, (p, float(i + 1))) for i, p in enumerate(pngs)]
    assert P.run_tasks(tasks, jobs=2) == 3
    assert all(p.stat().st_size > 100 for p in pngs)
    assert P.run_tasks(tasks, jobs=2) == 0
    assert np.isfinite(len(pngs))


def test_a_sweep_over_words_is_drawn_as_categories(tmp_path):
    """``dob.kind: [classical, snr]`` (Figure 60): categorical x, no unit scaling."""
    index = pd.Index(["classical", "snr"], name="dob.kind")
    tables = {
        m: pd.DataFrame({"dfmrac": [4.6, 6.3]}, index=index) for m in ("max_error_nm", "rmse_nm")
    }
    path = P.errors_plot(tables, ["dob.kind"], "snr", tmp_path / "e.png")
    assert path.stat().st_size > 1000
