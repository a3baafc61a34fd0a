"""Trace figures (npmdm_cli.report.traces) and the report pages, on a real `npmdm run --save-traces`.

A 0.2 s config with two controllers (pi_sfc, dfmrac) and one swept key with two values is
run once through the CLI; `npmdm report` then draws the figures and writes report.md and
report.html, which the tests inspect.
"""

from __future__ import annotations

import base64
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from npmdm_cli import __version__
from npmdm_cli.cli import app
from npmdm_cli.report.figures.common import envelope
from npmdm_cli.report.pages import report_all, report_experiment
from npmdm_cli.report.traces import (
    MAX_SCENARIOS,
    TRACE_FIGURES,
    trace_plots,
    trace_scenarios,
)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
CONTROLLERS = ["pi_sfc", "dfmrac"]
AMPLITUDES = [1e-7, 1e-6]
SLUGS = ["amplitude_m-1e-07", "amplitude_m-1e-06"]
EXPERIMENT = "tiny_traces"
IMAGE_LINK = re.compile(r"!\[[^\]]*\]\(([^)]+)\)")

CONFIG = {
    "name": EXPERIMENT,
    "description": "Tiny trace test",
    "table": "2",
    "duration_s": 0.2,
    "plant": {"parameters": "table10"},
    "dob": {"kind": "classical"},
    "sensor": {"noise_std_m": 1.0e-9},
    "controllers": CONTROLLERS,
    "reference": {"kind": "sine", "amplitude_m": 1.0e-7, "frequency_hz": 2.0},
    "sweep": {"product": {"reference.amplitude_m": AMPLITUDES}},
}


def _cli(*args: str) -> str:
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 0, result.output
    return result.output


def _run(root: Path, name: str, save_traces: bool) -> Path:
    cfg = root / f"{name}.yaml"
    cfg.write_text(yaml.safe_dump({**CONFIG, "name": name}, sort_keys=False))
    out = root / name
    _cli("run", str(cfg), "--out", str(out), *(["--save-traces"] if save_traces else []))
    return out


def _assert_png(path: Path) -> None:
    assert path.is_file(), path
    data = path.read_bytes()
    assert len(data) > 1000, path
    assert data.startswith(PNG_MAGIC), path


def _image_links(md: str) -> list[str]:
    return IMAGE_LINK.findall(md)


def _assert_self_contained(page: str) -> None:
    assert page.startswith("<!DOCTYPE html>")
    assert "data:image/png;base64," in page
    assert 'src="http' not in page
    assert "<script" not in page
    assert "<link" not in page
    for payload in re.findall(r'src="data:image/png;base64,([^"]+)"', page):
        assert base64.b64decode(payload).startswith(PNG_MAGIC)


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    """An experiment dir after `npmdm run --save-traces` and `npmdm report`."""
    root = tmp_path_factory.mktemp("results")
    out = _run(root, EXPERIMENT, save_traces=True)
    assert len(list((out / "traces").glob("*.npz"))) == len(CONTROLLERS) * len(AMPLITUDES)
    report_output = _cli("--verbose", "report", str(out))  # --verbose lists every file
    (out / "report_output.txt").write_text(report_output)
    return out


def test_every_trace_figure_is_a_png(results):
    trace_root = results / "plots" / "traces"
    assert sorted(p.name for p in trace_root.iterdir()) == sorted(SLUGS)
    for slug in SLUGS:
        assert sorted(p.name for p in (trace_root / slug).iterdir()) == sorted(TRACE_FIGURES)
        for name in TRACE_FIGURES:
            _assert_png(trace_root / slug / name)
    import matplotlib.image as mpimg

    h, w, _ = mpimg.imread(trace_root / SLUGS[0] / "error.png").shape
    assert 800 < w < 2000 and 500 < h < 1500  # ~11 in wide at 120 dpi


def test_report_lists_trace_figures_scenario_by_scenario(results):
    listed = [Path(line) for line in (results / "report_output.txt").read_text().splitlines()]
    traces = [p for p in listed if "traces" in p.parts]
    expected = [results / "plots" / "traces" / s / n for s in SLUGS for n in TRACE_FIGURES]
    assert traces == expected  # trace_plots's return, as report_experiment passes it on
    assert results / "comparison.csv" in listed
    scenarios = trace_scenarios(results)
    assert [s.slug for s in scenarios] == SLUGS  # ascending swept value
    assert [s.label for s in scenarios] == [f"amplitude (m) = {a:g}" for a in AMPLITUDES]
    assert all(sorted(s.runs["controller"]) == sorted(CONTROLLERS) for s in scenarios)


def test_report_md_mentions_controllers_and_links_existing_images(results):
    md = (results / "report.md").read_text()
    assert md.startswith(f"# {EXPERIMENT}\n")
    assert "Tiny trace test" in md
    assert "Reproduces thesis Table 2" in md
    assert f"npmdm {__version__}" in md
    assert "started" in md and "finished" in md
    assert "Runs: 4, failed: 0" in md
    for controller in CONTROLLERS:
        assert controller in md
    assert "## Maximum error (nm)" in md and "## RMSE (nm)" in md
    assert "| amplitude (m) | pi_sfc | dfmrac |" in md
    assert "## Simulated against published" in md  # table: "2" -> comparison.csv
    # Table 2's rows are controllers: the cell table says so, metrics with their unit
    head = "| table | controller (as printed) | controller | metric | published (nm) |"
    assert head in md
    assert "| RMSE (nm) |" in md and "| rmse_nm |" not in md
    assert "row_value" not in md
    links = _image_links(md)
    assert "plots/errors.png" in links
    for slug in SLUGS:
        for name in TRACE_FIGURES:
            assert f"plots/traces/{slug}/{name}" in links
    for link in links:
        assert not link.startswith(("/", "http"))
        _assert_png(results / link)


def test_report_html_is_self_contained(results):
    page = (results / "report.html").read_text()
    _assert_self_contained(page)
    md = (results / "report.md").read_text()
    assert page.count("data:image/png;base64,") == len(_image_links(md))
    for controller in CONTROLLERS:
        assert controller in page
    assert "<table>" in page


def test_report_all_writes_the_index(results, tmp_path):
    root = tmp_path / "all"
    shutil.copytree(results, root / EXPERIMENT)
    untraced = _run(tmp_path, "untraced", save_traces=False)
    shutil.move(untraced, root / "untraced")
    written = report_all(root)
    assert {p.relative_to(root).parts[0] for p in written} == {EXPERIMENT, "untraced"}
    md = (root / "report.md").read_text()
    assert md.startswith("# npmdm results\n")
    for name in (EXPERIMENT, "untraced"):
        assert f"## {name}" in md
        assert f"({name}/report.md)" in md
        assert (root / name / "report.md").is_file()
        assert (root / name / "report.html").is_file()
    assert "simulated / published" in md  # headline comparison
    links = _image_links(md)
    assert f"{EXPERIMENT}/plots/errors.png" in links
    assert f"{EXPERIMENT}/plots/traces/{SLUGS[0]}/error.png" in links
    assert "untraced/plots/errors.png" in links
    for link in links:
        _assert_png(root / link)
    page = (root / "report.html").read_text()
    _assert_self_contained(page)
    assert f'href="{EXPERIMENT}/report.html"' in page
    assert page.count("data:image/png;base64,") == len(links)


def test_results_without_traces_still_report(tmp_path):
    out = _run(tmp_path, "no_traces", save_traces=False)
    assert not (out / "traces").exists()
    (out / "plots" / "traces" / "stale").mkdir(parents=True)
    written = report_experiment(out)
    assert not any("traces" in p.parts for p in written)
    assert trace_plots(out) == []
    assert not (out / "plots" / "traces").exists()  # stale trace figures are removed
    md = (out / "report.md").read_text()
    assert "No traces saved" in md
    # config names Table 2: the published-vs-simulated figure, then the error metrics
    assert _image_links(md) == ["plots/published.png", "plots/errors.png"]
    _assert_self_contained((out / "report.html").read_text())


def test_non_adaptive_scenario_gets_only_error_and_control(results, tmp_path):
    d = tmp_path / "pi_only"
    shutil.copytree(results, d)
    runs = pd.read_csv(d / "runs.csv", dtype={"run_key": str})
    for key in runs.loc[runs["controller"] == "dfmrac", "run_key"]:
        (d / "traces" / f"{key}.npz").unlink()
    written = trace_plots(d)
    assert [p.relative_to(d / "plots" / "traces").as_posix() for p in written] == [
        f"{slug}/{name}" for slug in SLUGS for name in ("error.png", "control.png")
    ]
    for p in written:
        _assert_png(p)


def test_scenarios_are_capped_and_spread(tmp_path):
    n = 20
    amps = [1e-8 * (k + 1) for k in range(n)]
    rows = [
        {"run_key": f"k{k:02d}", "controller": "dfmrac", "status": "ok", "reference.amplitude_m": a}
        for k, a in enumerate(amps)
    ]
    pd.DataFrame(rows[::-1]).to_csv(tmp_path / "runs.csv", index=False)
    (tmp_path / "manifest.json").write_text(
        json.dumps(
            {
                "experiment": "cap",
                "sweep_keys": ["reference.amplitude_m"],
                "controllers": ["dfmrac"],
            }
        )
    )
    (tmp_path / "traces").mkdir()
    for row in rows:
        (tmp_path / "traces" / f"{row['run_key']}.npz").write_bytes(b"")
    scenarios = trace_scenarios(tmp_path)
    assert len(scenarios) == MAX_SCENARIOS
    values = [s.values["reference.amplitude_m"] for s in scenarios]
    assert values == sorted(values)
    assert values[0] == pytest.approx(amps[0]) and values[-1] == pytest.approx(amps[-1])
    assert len({s.slug for s in scenarios}) == MAX_SCENARIOS


def test_envelope_keeps_extremes_in_time_order():
    rng = np.random.default_rng(0)
    t = np.arange(100_000) * 1e-4
    y = rng.normal(size=t.size)
    y[12_345], y[67_890] = 50.0, -40.0
    tt, yy = envelope(t, y, bins=500)
    assert len(tt) <= 1000
    assert np.all(np.diff(tt) >= 0)
    assert yy.max() == 50.0 and yy.min() == -40.0
    short_t, short_y = envelope(t[:100], y[:100], bins=500)
    assert np.array_equal(short_y, y[:100])


def test_figures_drawn_as_parallel_jobs_equal_the_serial_ones(results, tmp_path):
    from PIL import Image

    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    for d, jobs in ((serial, 1), (parallel, 2)):
        shutil.copytree(results, d)
        shutil.rmtree(d / "plots")
        trace_plots(d, jobs=jobs)
    a = sorted(p.relative_to(serial) for p in (serial / "plots" / "traces").rglob("*.png"))
    b = sorted(p.relative_to(parallel) for p in (parallel / "plots" / "traces").rglob("*.png"))
    assert a == b and len(a) == len(SLUGS) * len(TRACE_FIGURES)
    for rel in a:
        x, y = (np.asarray(Image.open(d / rel)) for d in (serial, parallel))
        assert np.array_equal(x, y), rel
