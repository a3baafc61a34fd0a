"""Every shipped config validates and runs (shortened), and invalid mutations are rejected.

``test_shipped_config_*`` is parametrised over ``configs/*.yaml``, so a new config is
covered without touching this file. The mutation tests follow the BPX schema tests: a
valid config is broken one field at a time, and each break must exit 2 naming the key.
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path
from typing import Any

import pytest
from cli_helpers import (  # tests/integration/cli_helpers.py
    assert_config_error,
    assert_ok,
    cli,
    read_manifest,
    read_runs,
    write_config,
)

from npmdm_cli.config.yaml import load_yaml

REPO = Path(__file__).resolve().parents[2]
CONFIG_FILES = sorted((REPO / "configs").glob("*.yaml"))
SHORT_DURATION = 0.05


def test_there_are_configs() -> None:
    assert CONFIG_FILES, "configs/*.yaml is empty"


def _yaml_text(value: Any) -> str:
    """A ``--set`` value: JSON is YAML flow syntax and the strict loader reads it back."""
    return json.dumps(value)


def _short_value(key: str, value: Any) -> Any:
    """The first swept value, except where it would make the run long or invalid."""
    if key == "duration_s":
        return SHORT_DURATION
    if key == "metrics.window_s":
        return [0.0, None]
    return value


def shortening_overrides(path: Path) -> tuple[list[str], int]:
    """``--set`` items that cut a config to 0.05 s and one scenario; and its controller count.

    Sweeps are replaced as whole mappings (``sweep.product={...}``), one item per kind, so
    that every axis of the config is cut to its first value.
    """
    raw, _ = load_yaml(path)
    sets = [f"duration_s={SHORT_DURATION}"]
    if isinstance(raw.get("metrics"), dict) and "window_s" in raw["metrics"]:
        sets.append("metrics.window_s=[0.0, null]")
    sweep = raw.get("sweep") or {}
    for kind in ("product", "zip"):
        axes = sweep.get(kind) or {}
        if axes:
            first = {k: [_short_value(k, v[0])] for k, v in axes.items()}
            sets.append(f"sweep.{kind}={_yaml_text(first)}")
    return sets, len(raw["controllers"])


def _set_args(sets: list[str]) -> list[str]:
    return [arg for item in sets for arg in ("--set", item)]


@pytest.mark.parametrize("path", CONFIG_FILES, ids=lambda p: p.name)
def test_shipped_config_validates(path: Path) -> None:
    result = cli("validate", path)
    assert_ok(result)
    assert re.fullmatch(rf"{re.escape(str(path))}: ok \(\d+ runs?\)", result.stdout.strip())


@pytest.mark.parametrize("path", CONFIG_FILES, ids=lambda p: p.name)
def test_shipped_config_runs_shortened(path: Path, tmp_path: Path) -> None:
    sets, n_controllers = shortening_overrides(path)
    out = tmp_path / "out"
    dry = cli("run", path, "--dry-run", *_set_args(sets))
    assert_ok(dry)
    runs = "1 run" if n_controllers == 1 else f"{n_controllers} runs"
    ctrls = "1 controller" if n_controllers == 1 else f"{n_controllers} controllers"
    assert f"{runs} ({ctrls} x 1 scenario)" in dry.stdout
    result = cli("run", path, "--out", out, *_set_args(sets))
    assert_ok(result)
    frame = read_runs(out)
    assert len(frame) == n_controllers
    assert (frame["status"] == "ok").all(), frame[["controller", "reason"]]
    manifest = read_manifest(out)
    assert manifest["resolved_config"]["duration_s"] == SHORT_DURATION
    assert manifest["n_failed"] == 0


# --------------------------------------------------------------------------------------
# Mutation tests
# --------------------------------------------------------------------------------------

DELETE = object()


def rich_config() -> dict[str, Any]:
    """A valid config that sets every section, so each field can be broken."""
    return {
        "name": "mutations",
        "description": "every section set",
        "duration_s": 0.05,
        "sample_time_s": 1e-4,
        "seed": 3,
        "feedforward": True,
        "plant": {
            "parameters": "table10",
            "mass_kg": 2.0,
            "stiffness_N_per_m": 1000.0,
            "damping_N_s_per_m": 1.0,
            "friction": {"coulomb_N": 0.01, "stribeck_velocity_m_per_s": 0.2},
            "sign": "atan",
            "k_atg": 120.0,
            "substeps": "auto",
            "initial_state": [0.0, 0.0],
            "saturation": [-0.4, 0.75],
            "position_bound_m": 0.1,
        },
        "design": {
            "parameters": "table1",
            "q_lqr": [1.0, 1.0, 1.0e12],
            "r_lqr": 1.0,
            "lyapunov_q": [1.0, 1.0, 1.0],
        },
        "sensor": {"noise_std_m": 1e-9, "quantisation_m": 0.0},
        "estimator": {"cutoff_hz": 1000.0, "derivatives": "analytic", "discretisation": "zoh"},
        "dob": {"kind": "classical", "cutoff_rad_s": 1000.0},
        "controllers": [
            "pi_sfc",
            {"preset": "dfmrac", "name": "df", "gains": [10.0, 10.0, 1e3, 1e2, 1e2]},
        ],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        "metrics": {"window_s": [0.0, None], "position": "measured"},
        "sweep": {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
        "traces": {"every": 1},
    }


def _set_path(data: dict, dotted: str, value: Any) -> None:
    parts = dotted.split(".")
    node: Any = data
    for part in parts[:-1]:
        node = node[int(part)] if isinstance(node, list) else node.setdefault(part, {})
    last = parts[-1]
    if isinstance(node, list):
        node[int(last)] = value
    elif value is DELETE:
        del node[last]
    else:
        node[last] = value


def _p(key: str, bad: Any, expected: str, shown: str | None = None):
    """One mutation: ``key`` set to ``bad`` must fail, naming ``shown`` (default ``key``)."""
    ident = f"{key}={'<deleted>' if bad is DELETE else bad!r}"
    return pytest.param(key, bad, shown or key, expected, id=ident[:60])


MUTATIONS = [
    # top level
    _p("duration_s", 0, "greater than 0"),
    _p("duration_s", -1.0, "greater than 0"),
    _p("duration_s", "NO", "valid number"),
    _p("duration_s", DELETE, "required key missing"),
    _p("sample_time_s", 0, "greater than 0"),
    _p("sample_time_s", "off", "valid number"),
    _p("seed", -1, "greater than or equal to 0"),
    _p("seed", 1.5, "valid integer"),
    _p("feedforward", "maybe", "valid boolean"),
    _p("name", 5, "valid string"),
    _p("durations_s", 1.0, "did you mean 'duration_s'"),
    # plant
    _p("plant", 5, "mapping"),
    _p("plant.parameters", "table2", "'table1' or 'table10'"),
    _p("plant.mass_kg", -1, "greater than 0"),
    _p("plant.mass_kg", 0, "greater than 0"),
    _p("plant.mass_kg", "heavy", "valid number"),
    _p("plant.mass_kg", "NO", "valid number"),
    _p("plant.stiffness_N_per_m", 0, "greater than 0"),
    _p("plant.damping_N_s_per_m", -0.1, "greater than or equal to 0"),
    _p("plant.massKg", 1.0, "did you mean 'mass_kg'"),
    _p("plant.friction.coulomb_N", -1.0, "greater than or equal to 0"),
    _p("plant.friction.stribeck_velocity_m_per_s", 0, "greater than 0"),
    _p("plant.friction.colomb_N", 0.01, "did you mean 'coulomb_N'"),
    _p("plant.sign", "signum", "'atan' or 'exact'"),
    _p("plant.k_atg", 0, "greater than 0"),
    _p("plant.substeps", 0, ">= 1 or 'auto'"),
    _p("plant.substeps", "many", "'auto'"),
    _p("plant.initial_state", "zero", "valid tuple"),
    _p("plant.initial_state", [0.0, 0.0, 0.0], "at most 2"),
    _p("plant.saturation", [0.5, 0.5], "must be <"),
    _p("plant.saturation", [0.75, -0.4], "must be <"),
    _p("plant.position_bound_m", 0, "greater than 0"),
    _p("plant.external_force_N", "none", "valid number"),
    # design
    _p("design.parameters", "table3", "'table1' or 'table10'"),
    _p("design.q_lqr", [1.0, -1.0, 1.0], "greater than or equal to 0", "design.q_lqr.1"),
    _p("design.q_lqr", [1.0, 1.0, 1.0, 1.0], "at most 3"),
    _p("design.r_lqr", 0, "greater than 0"),
    _p("design.r_lqr", -1.0, "greater than 0"),
    _p("design.lyapunov_q", [1.0, 0.0, 1.0], "greater than 0", "design.lyapunov_q.1"),
    # sensor, estimator, dob
    _p("sensor.noise_std_m", -1e-9, "greater than or equal to 0"),
    _p("sensor.noise_std_m", "off", "valid number"),
    _p("sensor.quantisation_m", -5e-12, "greater than or equal to 0"),
    _p("estimator.cutoff_hz", 0, "greater than 0"),
    _p("estimator.derivatives", "numeric", "'analytic' or 'filter'"),
    _p("estimator.discretisation", "tustin", "'zoh' or 'bilinear'"),
    _p("dob.kind", "fancy", "'classical' or 'snr'"),
    _p("dob.cutoff_rad_s", -5.0, "greater than 0"),
    # controllers
    _p("controllers", [], "at least 1"),
    _p("controllers.0", "pid", "'pi_sfc'"),
    _p("controllers.0", "dfmrak", "did you mean 'dfmrac'"),
    _p("controllers.1.preset", "foo", "'dfmrac_un'"),
    _p(
        "controllers.1.gains", [1.0, -1.0, 1.0, 1.0, 1.0], "greater than 0", "controllers.1.gains.1"
    ),
    _p("controllers.1.gains", [1.0, 1.0], "2 values for 5 features", "controllers.1.gains"),
    _p("controllers.1.omega", [1.0] * 5, "less than 1", "controllers.1.omega.0"),
    _p("controllers.1.delay_samples", 0, "greater than or equal to 1"),
    _p("controllers.1.law", "magic", "'integral'"),
    _p("controllers.1.features", ["x9"], "'x9'", "controllers.1.features.0"),
    _p("controllers.1.name", "pi_sfc", "duplicate names", "controllers"),
    _p("controllers.1.gain", [1.0], "did you mean 'gains'"),
    # reference
    _p("reference.kind", "sin", "did you mean 'sine'"),
    _p("reference.kind", DELETE, "required key missing"),
    _p("reference.amplitude_m", -1e-6, "greater than or equal to 0"),
    _p("reference.frequency_hz", 0, "greater than 0"),
    _p("reference.frequency_hz", "NO", "valid number"),
    _p("reference.frequency_hz", DELETE, "required key missing"),
    _p("reference.amplitud_m", 1e-6, "did you mean 'amplitude_m'"),
    # metrics, traces
    _p("metrics.window_s", [0.04, 0.01], "must be > start", "metrics.window_s"),
    _p("metrics.window_s", [1.0, None], "after duration_s", "metrics.window_s"),
    _p("metrics.position", "estimated", "'measured' or 'true'"),
    _p("traces.every", 0, "greater than or equal to 1"),
    # sweep: the swept key is named
    _p("sweep.product", {"plant.mass_kg": []}, "needs at least one value", "plant.mass_kg"),
    _p("sweep.product", {"controllers.0": ["pi_sfc"]}, "cannot be swept", "controllers.0"),
    _p("sweep.product", {"plant.mass_kg": [1.0, -1.0]}, "with sweep", "plant.mass_kg"),
    _p("sweep.product", {"reference.amplitud_m": [1e-6]}, "unknown key", "reference.amplitud_m"),
    _p("sweep.product", {"plant.mass_kg": 3.0}, "valid list", "sweep.product.plant.mass_kg"),
    _p(
        "sweep.zip",
        {"plant.mass_kg": [1.0, 2.0], "plant.k_atg": [100.0]},
        "equal lengths",
        "sweep",
    ),
    _p("sweep.zip", {"reference.amplitude_m": [1e-6]}, "both in product and zip", "sweep"),
    _p("sweep.grid", {"plant.mass_kg": [1.0]}, "unknown key"),
]


MUTATIONS_BY_SET = [m for m in MUTATIONS if m.values[1] is not DELETE]  # --set cannot delete


def _names_key(stderr: str, shown: str) -> bool:
    """``shown`` appears as a key path: ``a.b.c:`` or (a validator's) ``a.b: c``."""
    if f" {shown}:" in stderr or f" {shown} " in stderr:
        return True
    parent, _, leaf = shown.rpartition(".")
    return bool(parent) and f" {parent}: {leaf}" in stderr


def test_rich_config_is_valid(tmp_path: Path) -> None:
    path = write_config(tmp_path / "rich.yaml", rich_config())
    result = cli("validate", path)
    assert_ok(result)
    assert "ok (4 runs)" in result.stdout


@pytest.mark.parametrize(("key", "bad", "shown", "expected"), MUTATIONS)
def test_mutation_in_file_is_rejected(
    tmp_path: Path, key: str, bad: Any, shown: str, expected: str
) -> None:
    cfg = copy.deepcopy(rich_config())
    _set_path(cfg, key, bad)
    path = write_config(tmp_path / "mutated.yaml", cfg)
    result = cli("validate", path)
    assert_config_error(result, str(path), expected)
    assert _names_key(result.stderr, shown), f"{shown!r} not named in:\n{result.stderr}"
    first = result.stderr.strip().splitlines()[0]
    if bad is not DELETE and not key.startswith("sweep.") and ": <root>: " not in first:
        # the key is in the file, so its line (or its parent's) is given; a cross-field
        # error of the top-level model names <root> and no line
        assert re.match(rf"{re.escape(str(path))}:\d+: ", first), first


@pytest.mark.parametrize(("key", "bad", "shown", "expected"), MUTATIONS_BY_SET)
def test_mutation_by_set_is_rejected(
    tmp_path: Path, key: str, bad: Any, shown: str, expected: str
) -> None:
    path = write_config(tmp_path / "rich.yaml", rich_config())
    value = bad if isinstance(bad, str) else json.dumps(bad)  # strings unquoted, as typed
    result = cli("validate", path, "--set", f"{key}={value}")
    assert_config_error(result, str(path), expected)
    assert _names_key(result.stderr, shown), f"{shown!r} not named in:\n{result.stderr}"
