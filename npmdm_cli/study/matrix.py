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
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from npmdm_cli import __version__
from npmdm_cli.config.loader import ConfigError, format_validation_error
from npmdm_cli.config.schema import ControllerConfig, ExperimentConfig

#: A sweep larger than this is refused before anything is allocated.
MAX_RUNS = 1_000_000


def _code_fingerprint() -> str:
    """Hash of the package's source files: a run key changes whenever the code does.

    With the version alone, a development change (same version, new kernel) would silently
    reuse stale records; with the source hash it never does.
    """
    h = hashlib.sha256()
    pkg = Path(__file__).resolve().parents[1]
    for path in sorted(pkg.rglob("*")):
        if path.suffix in (".py", ".csv") and "__pycache__" not in path.parts:
            h.update(path.relative_to(pkg).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


CODE_FINGERPRINT = _code_fingerprint()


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


def canonical_json(obj: Any) -> str:
    """Deterministic JSON (sorted keys, no spaces) for hashing."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def content_hash(obj: Any) -> str:
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()


def noise_seed(scenario_hash: str, base_seed: int) -> int:
    """Seed for the run's noise: ``SeedSequence([hash, base_seed])`` reduced to 64 bits."""
    ss = np.random.SeedSequence([int(scenario_hash[:32], 16), base_seed])
    return int(ss.generate_state(2, dtype=np.uint32).view(np.uint64)[0])


def set_dotted(data: dict, dotted: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for ``dotted = "a.b.c"``; list indices allowed."""
    parts = dotted.split(".")
    cur: Any = data
    for i, part in enumerate(parts[:-1]):
        if isinstance(cur, list) and part.isdigit():
            cur = cur[int(part)]
            continue
        if not isinstance(cur, dict):
            raise ConfigError([f"{dotted}: {'.'.join(parts[: i + 1])} is not a mapping"])
        nxt = cur.get(part)
        if nxt is None:
            nxt = cur[part] = {}
        cur = nxt
    last = parts[-1]
    if isinstance(cur, list) and last.isdigit():
        cur[int(last)] = value
    elif isinstance(cur, dict):
        cur[last] = value
    else:
        raise ConfigError([f"{dotted}: {'.'.join(parts[:-1])} is not a mapping"])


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


def expand(
    raw: dict, source: str, lines: dict | None = None, experiment: str | None = None
) -> list[Run]:
    """Expand a raw config mapping into its runs (validating every scenario).

    Raises
    ------
    ConfigError
        On an invalid config, an invalid swept value (named by its sweep key), or a
        matrix larger than :data:`MAX_RUNS`.
    """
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
    template = {k: v for k, v in raw.items() if k != "sweep"}
    for combo in combinations(base):
        data = copy.deepcopy(template)
        for key, value in combo.items():
            try:
                set_dotted(data, key, value)
            except ConfigError as exc:
                kind = "product" if key in base.sweep.product else "zip"
                line = (lines or {}).get(("sweep", kind, key))
                where = f"{source}:{line}" if line is not None else source
                raise ConfigError([f"{where}: sweep.{kind}.{p}" for p in exc.problems]) from None
        try:
            scenario = ExperimentConfig.model_validate(data)
        except ValidationError as exc:
            where = ", ".join(f"{k}={v!r}" for k, v in combo.items())
            problems = format_validation_error(exc, source, {}, data=data)
            raise ConfigError([f"{p} (with sweep {where})" for p in problems]) from None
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
