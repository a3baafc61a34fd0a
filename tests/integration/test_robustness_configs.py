"""Robustness of ``npmdm validate`` and ``run`` against any config, valid or not.

A property test (hypothesis) mutates a tiny config one to three fields at a time with
valid, out-of-range and wrong-typed values, NaN/inf, booleans and YAML-1.1 words: every
outcome is exit 0, 1 or 2 and never a traceback, and validate and run agree on exit 2.
Tests that first pinned bugs found this way (booleans in number lists, dwell lengths, a
degenerate design model, an empty metrics window) now guard their fixes.
"""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from helpers import (  # noqa: I001  (tests/integration/helpers.py)
    assert_no_traceback,
    cli,
    read_manifest,
    read_runs,
    tiny_config,
    write_config,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

NAN = float("nan")
INF = float("inf")

# --------------------------------------------------------------------------------------
# property: any config ends with exit 0, 1 or 2 and never a traceback
# --------------------------------------------------------------------------------------

FUZZ_BASE = tiny_config(name="fuzz")
#: (dotted path, candidate values): valid, out of range, wrong type, NaN/inf, booleans
#: and YAML-1.1 words. Values that would make a run slow (long durations, tiny sample
#: times, huge k_atg, many substeps) are left out.
MUTATIONS: list[tuple[str, list[Any]]] = [
    ("duration_s", [0.05, 0.1, 1e-5, 0.0, -0.05, NAN, INF, True, "NO", "0.05", None, [0.05]]),
    ("sample_time_s", [1e-4, 2e-4, 0.0, -1e-4, NAN, INF, False, "off", None]),
    ("seed", [0, 7, -1, 1.5, True, "NO", 2**64]),
    ("feedforward", [True, False, "off", "NO", 0, 1, 2, 0.5, None]),
    ("name", ["other", 5, None, ""]),
    ("description", ["x", 3, None]),
    ("reference.amplitude_m", [1e-6, 0.0, -1e-6, 1e-3, 1.0, NAN, INF, True, "1e-6", "NO"]),
    ("reference.frequency_hz", [5.0, 0.0, -5.0, 1e3, NAN, INF, True, "off"]),
    ("reference.kind", ["sine", "constant", "sinus", "", 3, None]),
    (
        "reference",
        [
            {"kind": "constant", "value_m": 1e-6},
            {"kind": "double_step", "height_m": 1e-6, "dwell_s": 0.01},
            {"kind": "multi_step", "waypoints_m": [0.0, 1e-6], "dwell_s": 0.01},
            {"kind": "multi_step", "waypoints_m": []},
            {},
            "sine",
            None,
        ],
    ),
    ("sensor.noise_std_m", [0.0, 1e-9, -1e-9, NAN, "off", True]),
    ("sensor.quantisation_m", [0.0, 5e-12, -1.0, INF]),
    ("plant.k_atg", [100.0, 1e4, 0.0, -1.0, NAN, True, "NO"]),
    ("plant.substeps", ["auto", 1, 2, 0, -3, 1.5, "two", True, None]),
    ("plant.saturation", [[-0.4, 0.75], [0.75, -0.4], [0.0, 0.0], [-0.4], [-1, 0, 1], "off"]),
    ("plant.position_bound_m", [0.1, 1e-12, 0.0, -0.1, INF]),
    ("plant.parameters", ["table10", "table1", "table99", 10, None]),
    ("plant.mass_kg", [1.0, 0.0, -1.0, NAN, True, "NO"]),
    ("plant.sign", ["atan", "exact", "off", True]),
    ("design.q_lqr", [[1.0, 1.0], [-1.0, 1.0, 1.0], [NAN, 1.0, 1.0], "NO"]),
    ("design.r_lqr", [0.0, -1.0, NAN, "NO", 1e-3]),
    ("design.mass_kg", [2.0, 1e-300, 0.0, True]),
    ("estimator.cutoff_hz", [1000.0, 500.0, 0.0, -1.0, NAN]),
    ("estimator.derivatives", ["analytic", "filter", "nope"]),
    ("estimator.discretisation", ["zoh", "bilinear", "tustin"]),
    ("dob.kind", ["none", "classical", "snr", "off", True]),
    (
        "metrics.window_s",
        [[0.0, None], [0.01, 0.04], [0.04, 0.01], [0.04999, None], [0.2, None], [-1, None]],
    ),
    ("metrics.position", ["measured", "true", "NO"]),
    ("traces.every", [1, 0, -1, 1.5]),
    (
        "controllers",
        [[], ["pi_sfc"], ["nope"], ["pi_sfc", "pi_sfc"], "pi_sfc", [None], [{"preset": 3}]],
    ),
    (
        "controllers.0",
        [
            {"preset": "nope"},
            {"preset": "dfmrac", "features": ["x9"]},
            {"preset": "dfmrac", "features": ["x1", "x2"], "gains": [1.0, 1.0], "omega": [0.5]},
            {"preset": "dfmrac", "features": ["x1", "x2"], "gains": [1.0, 1.0], "omega": [0.5] * 2},
            {"preset": "new_mrac", "gains": [1.0]},
            {"preset": "new_mrac", "gains": [10.0] * 6},
            {"preset": "dfmrac", "omega": [1.0] * 5},
            {"preset": "dfmrac", "omega": [-0.1] * 5},
            {"preset": "dfmrac", "delay_samples": 0},
            {"preset": "dfmrac", "delay_samples": 3},
            {"preset": "sigma_mrac", "sigma": -1.0},
            {"preset": "proj_mrac", "w_max": 0.5},
            {"preset": "dfmrac", "gains": [NAN] * 5},
            {"preset": "dfmrac", "gains": [INF] * 5},
            {"preset": "dfmrac", "gainz": [1.0] * 5},
            {"preset": "dfmrac", "law": "integral"},
            {"preset": "dfmrac", "law": "nope"},
            {"preset": "pi_sfc", "sign": "off"},
            {"preset": "dfmrac", "initial_weights": [0.0] * 5},
            {"preset": "dfmrac", "initial_weights": [0.0] * 2},
            {"preset": "e_mrac", "name": "pi_sfc"},
        ],
    ),
    ("controllers.1.gains", [[10.0] * 5, [1.0], [10.0] * 6, [-1.0] * 5, [0.0] * 5, "NO", 10.0]),
    ("controllers.1.preset", ["dfmrac_un", "taylor_mrac", "DFMRAC", "nope", None]),
    ("durations_s", [0.05]),
    ("plant.masss_kg", [1.0]),
    ("reference.amplitude", [1e-6]),
    ("controllers.1.gainz", [[1.0]]),
    ("extra", [{"a": 1}, None]),
    (
        "sweep",
        [
            {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
            {"product": {"plant.position_bound_m": [0.1, 1e-12]}},
            {"product": {"feedforward": [True, False]}},
            {"zip": {"reference.amplitude_m": [1e-6, 2e-6], "seed": [1, 2]}},
            {"zip": {"reference.amplitude_m": [1e-6], "seed": [1, 2]}},
            {"product": {"reference.amplitude_m": []}},
            {"product": {"nope.key": [1]}},
            {"product": {"reference.amplitude_m": [NAN]}},
            {"product": {"controllers.0.preset": ["pi_sfc"]}},
            {"product": {"reference.amplitude_m.x": [1]}},
            {"product": {"reference.amplitude_m": [1e-6]}, "zip": {"reference.amplitude_m": [1]}},
            {"prodct": {}},
            {"product": "abc"},
            [],
        ],
    ),
]


def set_path(data: Any, dotted: str, value: Any) -> None:
    """``data[a][b] = value`` for ``"a.b"``; a preset name in a list becomes a mapping.

    A path that crosses a scalar replaces it by a mapping; one that crosses a list with
    a non-index component or a missing index leaves ``data`` unchanged.
    """
    parts = dotted.split(".")
    cur = data
    for part in parts[:-1]:
        if isinstance(cur, list) and part.isdigit() and int(part) < len(cur):
            nxt = cur[int(part)]
            if not isinstance(nxt, (dict, list)):
                nxt = cur[int(part)] = {"preset": nxt} if isinstance(nxt, str) else {}
        elif isinstance(cur, dict):
            nxt = cur.get(part)
            if not isinstance(nxt, (dict, list)):
                nxt = cur[part] = {}
        else:
            return
        cur = nxt
    last = parts[-1]
    if isinstance(cur, list) and last.isdigit() and int(last) < len(cur):
        cur[int(last)] = value
    elif isinstance(cur, dict):
        cur[last] = value


mutation = st.sampled_from(MUTATIONS).flatmap(
    lambda entry: st.tuples(st.just(entry[0]), st.sampled_from(entry[1]))
)


def _check_outcome(cfg_path: Path, out: Path, validated, ran) -> None:
    for result in (validated, ran):
        assert_no_traceback(result)
    assert validated.exit_code in (0, 2), validated.output + validated.stderr
    assert ran.exit_code in (0, 1, 2), ran.output + ran.stderr
    assert (validated.exit_code == 2) == (ran.exit_code == 2), (validated.stderr, ran.stderr)
    if ran.exit_code == 2:
        lines = ran.stderr.splitlines()
        assert lines, "exit 2 without a message"
        for line in lines + validated.stderr.splitlines():
            assert line.startswith(str(cfg_path)), f"line does not name the file: {line!r}"
        assert not (out / "runs.csv").exists()
        return
    frame = read_runs(out)
    assert len(frame) == read_manifest(out)["n_runs"] > 0
    ok = frame["status"] == "ok"
    assert frame["status"].isin(["ok", "failed"]).all()
    assert np.isfinite(frame.loc[ok, "rmse_nm"]).all(), frame.loc[ok]
    if ran.exit_code == 0:
        assert ok.all()
    else:
        assert (~ok).any()
        reasons = frame.loc[~ok, "reason"]
        assert reasons.notna().all() and (reasons.str.len() > 0).all(), reasons
        for key in frame.loc[~ok, "run_key"]:
            assert f"failed: {key}" in ran.stderr


@settings(
    max_examples=25,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(st.lists(mutation, min_size=1, max_size=3))
def test_any_config_exits_0_1_or_2_without_traceback(mutations) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    for path, value in mutations:
        set_path(data, path, copy.deepcopy(value))
    with tempfile.TemporaryDirectory() as tmp:
        cfg_path = write_config(Path(tmp) / "fuzz.yaml", data)
        out = Path(tmp) / "out"
        validated = cli("validate", cfg_path)
        ran = cli("run", cfg_path, "--out", out)
        _check_outcome(cfg_path, out, validated, ran)


@pytest.mark.parametrize(
    "path, value",
    [
        ("controllers.1.gains", [True] * 5),
        ("design.q_lqr", [True, 1.0, 1.0]),
        ("plant.initial_state", [True, 0.0]),
        ("metrics.window_s", [0.0, True]),
    ],
)
def test_bool_inside_a_number_list_is_a_config_error(tmp_path: Path, path, value) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    set_path(data, path, value)
    cfg_path = write_config(tmp_path / "c.yaml", data)
    result = cli("validate", cfg_path)
    assert result.exit_code == 2, result.output
    assert path.split(".")[-1] in result.stderr


def test_multi_step_dwell_length_is_a_config_error(tmp_path: Path) -> None:
    ref = {"kind": "multi_step", "waypoints_m": [0.0, 1e-6], "dwell_s": [0.01, 0.01, 0.01]}
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config(reference=ref))
    result = cli("validate", cfg_path)
    assert result.exit_code == 2, result.output
    assert "dwell_s" in result.stderr


def test_degenerate_design_model_is_a_config_error(tmp_path: Path) -> None:
    data = copy.deepcopy(FUZZ_BASE)
    set_path(data, "design.mass_kg", 1e-300)
    cfg_path = write_config(tmp_path / "c.yaml", data)
    for args in (["validate", cfg_path], ["run", cfg_path, "--out", tmp_path / "out"]):
        result = cli(*args)
        assert result.exit_code == 2, result.output + result.stderr
        assert result.stderr.startswith(f"{cfg_path}: design:")


@pytest.mark.parametrize(
    "top",
    [{"duration_s": 1e-5}, {"metrics": {"window_s": [0.04999, None]}}, {"sample_time_s": 1.0}],
    ids=["shorter-than-a-sample", "window-after-last-sample", "sample-time-over-duration"],
)
def test_empty_metrics_window_is_never_ok(tmp_path: Path, top: dict) -> None:
    cfg_path = write_config(tmp_path / "c.yaml", tiny_config(**top))
    out = tmp_path / "out"
    result = cli("run", cfg_path, "--out", out)
    assert_no_traceback(result)
    assert result.exit_code in (1, 2), result.output
    if result.exit_code == 1:
        frame = read_runs(out)
        assert (frame["status"] == "failed").all()
        assert frame["reason"].str.contains("no samples").all(), frame["reason"]
