"""The run matrix: a config's sweep expanded into runs, each with a content-hash key.

A run is one scenario (the config with one combination of swept values applied) and one
controller. Its key is a hash of everything that determines its result (the resolved
scenario, the controller and the package version), so a key never depends on the run's
position in the matrix; the sensor-noise seed derives from the scenario's hash in the same
way from the content that generates the noise (the sensor settings and the sample time;
see :func:`noise_seed`), so every controller and every scenario of a sweep that shares
those sees the same noise (common random numbers), and the seed never depends on a run's
position in the matrix.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from npmdm_cli.config.errors import (
    ConfigError,
    format_validation_error,
    line_for,
    short_repr,
    valid_keys_from_model,
    where,
)
from npmdm_cli.config.limits import MAX_SWEEP_RUNS
from npmdm_cli.config.overrides import PathError, set_path
from npmdm_cli.config.schema import ExperimentConfig, canonical
from npmdm_cli.control.laws import ControllerConfig
from npmdm_cli.fingerprint import __version__, source_hash

#: A sweep larger than this is refused before anything is allocated (config.limits).
MAX_RUNS = MAX_SWEEP_RUNS


#: Hash of the sources that compute a run's record: a run key changes whenever that code
#: does. With the version alone, a development change (same version, new kernel) would
#: silently reuse stale records; with the source hash it never does. The report, thesis
#: comparison, calibration and CLI code only read records, so editing them keeps records.
NUMERICAL_SOURCES = (
    "__init__.py",
    "util",
    "config",
    "models",
    "control",
    "engine",
    "analysis",
    "study",
)
CODE_FINGERPRINT = source_hash(*NUMERICAL_SOURCES)


@dataclass(frozen=True)
class Run:
    """One cell of the run matrix."""

    key: str
    experiment: str
    controller: str
    swept: dict[str, Any]
    scenario: ExperimentConfig
    ctrl: ControllerConfig
    noise_seed: int


def content_hash(obj: Any) -> str:
    """SHA-256 of :func:`~npmdm_cli.config.schema.canonical` JSON (the run keys' hash)."""
    return hashlib.sha256(canonical(obj).encode()).hexdigest()


def noise_seed(scenario_hash: str, base_seed: int) -> int:
    """Seed for the run's noise: ``SeedSequence([hash, base_seed])`` reduced to 64 bits."""
    ss = np.random.SeedSequence([int(scenario_hash[:32], 16), base_seed])
    return int(ss.generate_state(2, dtype=np.uint32).view(np.uint64)[0])


def validate(raw: dict, source: str, lines: dict | None = None) -> ExperimentConfig:
    """Validate a raw mapping; pydantic errors become a :class:`ConfigError`."""
    try:
        return ExperimentConfig.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, source, lines or {}, data=raw)) from None


def combinations(cfg: ExperimentConfig) -> list[dict[str, Any]]:
    """Every combination of swept values, product axes first, zip rows last."""
    prod_keys = list(cfg.sweep.product)
    zip_keys = list(cfg.sweep.zip)
    zip_rows = list(zip(*cfg.sweep.zip.values(), strict=True)) if zip_keys else [()]
    out = []
    for values in itertools.product(*cfg.sweep.product.values()):
        for zrow in zip_rows:
            out.append(
                {
                    **dict(zip(prod_keys, values, strict=True)),
                    **dict(zip(zip_keys, zrow, strict=True)),
                }
            )
    return out


def matrix_size(cfg: ExperimentConfig) -> int:
    n = math.prod(len(v) for v in cfg.sweep.product.values())
    if cfg.sweep.zip:
        n *= len(next(iter(cfg.sweep.zip.values())))
    return n * len(cfg.controllers)


@functools.cache
def _valid_keys() -> dict[tuple, list[str]]:
    return valid_keys_from_model(ExperimentConfig)


def _apply_combo(
    template: dict, combo: dict[str, Any], base: ExperimentConfig, source: str, lines: dict
) -> tuple[dict, dict[tuple, Any]]:
    """The scenario's raw mapping, and the file place of each swept key path."""
    data = copy.deepcopy(template)
    places: dict[tuple, Any] = {}
    for key, value in combo.items():
        kind = "product" if key in base.sweep.product else "zip"
        line = line_for(("sweep", kind, key), lines)
        try:
            path = set_path(data, key, value)
        except PathError as exc:
            raise ConfigError([f"{where(source, line)}: sweep.{kind}.{key}: {exc}"]) from None
        places[path] = line
    return data, places


def _scenario(data: dict, combo: dict, places: dict, source: str, lines: dict) -> ExperimentConfig:
    """Validate one scenario; a problem names the sweep entry's line and the combination."""
    try:
        return ExperimentConfig.model_validate(data)
    except ValidationError as exc:
        located = {k: v for k, v in lines.items() if not any(k[: len(p)] == p for p in places)}
        for path, line in places.items():  # the swept path and what setting it created
            for end in range(len(path), 0, -1):
                if line is None or (end < len(path) and path[:end] in lines):
                    break
                located[path[:end]] = line
        problems = format_validation_error(exc, source, located, _valid_keys(), data=data)
        combination = ", ".join(f"{k}={short_repr(v)}" for k, v in combo.items())
        raise ConfigError([f"{p} (with sweep {combination})" for p in problems]) from None


def _scenario_runs(scenario: ExperimentConfig, combo: dict, name: str) -> list[Run]:
    """The runs of one scenario: one per controller, keyed by content."""
    # defaults left out: a new config field (at its default) changes no seed or key
    scen_dump = scenario.model_dump(
        mode="json",
        exclude_defaults=True,
        exclude={"sweep", "controllers", "name", "description", "table", "traces"},
    )
    # Common random numbers: the noise depends only on what generates it (the sensor and
    # the sample time), so scenarios that differ elsewhere (a DOB kind, an amplitude,
    # k_atg) and every controller of a scenario are compared on the same noise.
    noise_hash = content_hash(
        {
            "sensor": scenario.sensor.model_dump(mode="json", exclude_defaults=True),
            "sample_time_s": scenario.sample_time_s,
        }
    )
    seed = noise_seed(noise_hash, scenario.seed)
    runs = []
    for ctrl in scenario.controllers:
        key = content_hash(
            {
                "version": __version__,
                "code": CODE_FINGERPRINT,
                "scenario": scen_dump,
                "controller": ctrl.model_dump(mode="json", exclude_defaults=True),
            }
        )[:16]
        runs.append(
            Run(
                key=key,
                experiment=name,
                controller=ctrl.label,
                swept=dict(combo),
                scenario=scenario,
                ctrl=ctrl,
                noise_seed=seed,
            )
        )
    return runs


def expand(
    raw: dict, source: str, lines: dict | None = None, experiment: str | None = None
) -> list[Run]:
    """Expand a raw config mapping into its runs (validating every scenario).

    Raises
    ------
    ConfigError
        On an invalid config, an invalid swept value or key path (named by its sweep
        entry's line, with "did you mean" for an unknown key), a matrix larger than
        :data:`MAX_RUNS`, or two cells of the matrix that are the same run.
    """
    lines = lines or {}
    base = validate(raw, source, lines)
    size = matrix_size(base)
    if size > MAX_RUNS:
        raise ConfigError(
            [
                f"{source}: sweep: {size:,} runs requested; the limit is {MAX_RUNS:,} (split the sweep)"
            ]
        )
    name = experiment or base.name or "experiment"
    runs: list[Run] = []
    seen: dict[str, dict] = {}
    template = {k: v for k, v in raw.items() if k != "sweep"}
    for combo in combinations(base):
        data, places = _apply_combo(template, combo, base, source, lines)
        scenario = _scenario(data, combo, places, source, lines)
        for run in _scenario_runs(scenario, combo, name):
            if run.key in seen:
                raise ConfigError([_same_run(source, lines, run, seen[run.key])])
            seen[run.key] = combo
            runs.append(run)
    return runs


def _same_run(source: str, lines: dict, run: Run, first: dict) -> str:
    def show(combo: dict) -> str:
        return ", ".join(f"{k}={short_repr(v)}" for k, v in combo.items()) or "no sweep"

    return (
        f"{where(source, lines.get(('sweep',)))}: sweep: {show(first)} and {show(run.swept)} "
        f"are the same run of {run.controller!r} (a repeated value?)"
    )
