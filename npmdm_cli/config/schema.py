"""Experiment configuration: strict, immutable pydantic models of the YAML files in ``configs/``.

A controller is :data:`npmdm_cli.control.laws.ControllerConfig`, a union on the law whose
members live in the law modules; the reference union is
:data:`npmdm_cli.models.references.kinds.Reference` (whether the plant can follow it,
:mod:`npmdm_cli.config.references`), the loop's sections :mod:`npmdm_cli.config.sections`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator, model_validator

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.references import reference_problem, reference_speed
from npmdm_cli.config.scenario import ScenarioField
from npmdm_cli.config.sections import (
    MAX_SUBSTEPS,
    DesignConfig,
    DobConfig,
    EstimatorConfig,
    PlantConfig,
    SensorConfig,
)
from npmdm_cli.control.laws import ControllerConfig
from npmdm_cli.control.laws.base import PresetName
from npmdm_cli.control.laws.options import ControllerDefaults
from npmdm_cli.models.friction import sign_code
from npmdm_cli.models.parameters import NonNegative, Positive, Strict
from npmdm_cli.models.plant_setup import required_substeps
from npmdm_cli.models.references.kinds import Reference
from npmdm_cli.util import run_size

#: Without ``metrics.window_s`` the metrics start at ``min(1 s, duration_s / 2)``: the start
#: transient (the integrator and the adaptive weights settling from rest) is left out.
DEFAULT_WINDOW_START_S = 1.0


class MetricsConfig(Strict):
    """Evaluation window ``[start, end]`` (s; end None: the run's end) and which position
    enters ``e = r - x1`` (Eq. 35-36). Eq. 35-36 define no window: it is a hypothesis
    (``docs/usage.md``, "The metric window"), and a calibration can fit ``metrics.window_s.0``."""

    window_s: tuple[NonNegative, NonNegative | None] = (0.0, None)
    position: Literal["measured", "true"] = Field(
        "measured", description="measured: x1 as the interferometer reads it; true: the state"
    )

    @model_validator(mode="after")
    def _window(self) -> MetricsConfig:
        t0, t1 = self.window_s
        if t1 is not None and not t1 > t0:
            raise ValueError(f"window_s: end ({t1}) must be > start ({t0})")
        return self


class SweepConfig(Strict):
    """Sweep over dotted keys: the cartesian product of ``product``, times the ``zip`` rows."""

    product: dict[str, list] = Field(default_factory=dict)
    zip: dict[str, list] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check(self) -> SweepConfig:
        for key, values in {**self.product, **self.zip}.items():
            if not values:
                raise ValueError(f"{key}: needs at least one value")
            if key.split(".")[0] in ("sweep", "controllers", "name"):
                raise ValueError(f"{key}: cannot be swept")
        for key, values in self.product.items():
            _no_repeats(f"product.{key}", [canonical(v) for v in values])
        lengths = {len(v) for v in self.zip.values()}
        if len(lengths) == 1:
            rows = [canonical(row) for row in zip(*self.zip.values(), strict=True)]
            _no_repeats(f"zip.{next(iter(self.zip))}", rows)
        both = set(self.product) & set(self.zip)
        if both:
            raise ValueError(f"keys both in product and zip: {sorted(both)}")
        if len(lengths) > 1:
            raise ValueError(f"zip lists must have equal lengths, got {sorted(lengths)}")
        return self


def canonical(value: object) -> str:
    """Deterministic JSON (sorted keys, no spaces): a swept value as its run key sees it
    (``1e-7`` and ``1.0e-7`` are one value), and what run keys hash."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


def _no_repeats(key: str, values: list[str]) -> None:
    first: dict[str, int] = {}
    for index, value in enumerate(values):
        if value in first:
            raise ValueError(
                f"{key}: {value} is given twice (items {first[value]} and {index}): "
                "the same runs twice"
            )
        first[value] = index


class TraceConfig(Strict):
    """What ``--save-traces`` keeps: every n-th sample (keeps long runs light)."""

    every: int = Field(1, ge=1)
    save: bool = Field(False, description="always keep traces, as if --save-traces were given")


class ExperimentConfig(Strict):
    """One experiment: what a YAML file in ``configs/`` declares."""

    name: str | None = Field(None, description="experiment name, also the results folder")
    description: str = ""
    table: str | None = Field(None, description="thesis table(s) this experiment reproduces")
    sample_time_s: Positive = Field(1e-4, description="controller sample time (Section 1.4.1)")
    duration_s: Positive
    plant: PlantConfig = PlantConfig()
    design: DesignConfig = DesignConfig()
    feedforward: bool = Field(True, description="Eq. (31) if true, Eq. (12) if false")
    sensor: SensorConfig = SensorConfig()
    estimator: EstimatorConfig = EstimatorConfig()
    dob: DobConfig = DobConfig()
    controllers: list[ControllerConfig] = Field(min_length=1)
    controller_defaults: dict[PresetName, ControllerDefaults] = Field(
        default_factory=dict, description="per preset: options of all its controllers"
    )
    reference: Reference
    metrics: MetricsConfig = MetricsConfig()
    sweep: SweepConfig = SweepConfig()
    traces: TraceConfig = TraceConfig()
    seed: int = Field(0, ge=0, description="mixed into every run's content-derived seed")
    scenario: ScenarioField = None  # robustness events (config.scenario), after duration/plant

    @field_validator("name")
    @classmethod
    def _file_name(cls, v: str | None) -> str | None:
        if v is not None and (why := limits.name_problem(v)):
            raise ValueError(why)
        return v

    @model_validator(mode="before")
    @classmethod
    def _default_window(cls, data: object) -> object:
        """Fill in the default metric window (:data:`DEFAULT_WINDOW_START_S`)."""
        if not isinstance(data, dict):
            return data
        metrics, duration = data.get("metrics", {}), data.get("duration_s")
        if not isinstance(metrics, dict) or "window_s" in metrics:
            return data
        if isinstance(duration, bool) or not isinstance(duration, int | float) or duration <= 0:
            return data  # reported by the field's own validation
        start = min(DEFAULT_WINDOW_START_S, float(duration) / 2)
        return {**data, "metrics": {**metrics, "window_s": (start, None)}}

    @field_validator("controllers", mode="before")
    @classmethod
    def _names_to_presets(cls, v: object) -> object:
        return [controller_mapping(x) for x in v] if isinstance(v, list) else v

    @model_validator(mode="after")
    def _cross(self) -> ExperimentConfig:
        labels = [c.label for c in self.controllers]
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise ValueError(f"controllers: duplicate names {dup}; give each a 'name'")
        for c in self.controllers:
            w0 = getattr(self.controller_defaults.get(c.preset), "initial_weights", None)
            n = len(c.law_features_gains()[1])
            if w0 is not None and len(w0) != n:
                raise ValueError(
                    f"controller_defaults.{c.preset}.initial_weights: {len(w0)} values for "
                    f"the preset's {n} features"
                )
        if self.duration_s < self.sample_time_s:
            raise ValueError(
                f"duration_s ({self.duration_s}) is shorter than one sample ({self.sample_time_s})"
            )
        t0, t1 = self.metrics.window_s
        after = f"after duration_s {self.duration_s}"
        if t1 is not None and t1 > self.duration_s:
            raise ValueError(f"metrics.window_s: ends at {t1} s, {after}")
        if t0 >= self.duration_s:
            raise ValueError(f"metrics.window_s: starts at {t0} s, {after}")
        nyquist_hz = 0.5 / self.sample_time_s
        if self.estimator.cutoff_hz > nyquist_hz:
            raise ValueError(
                f"estimator.cutoff_hz: {self.estimator.cutoff_hz:g} Hz is above the Nyquist "
                f"frequency {nyquist_hz:g} Hz of sample_time_s"
            )
        if self.dob.cutoff_rad_s > 2 * math.pi * nyquist_hz:
            raise ValueError(
                f"dob.cutoff_rad_s: {self.dob.cutoff_rad_s:g} rad/s is above the Nyquist "
                f"frequency of sample_time_s"
            )
        plant = self.plant
        try:
            need = required_substeps(
                plant.resolved(), sign_code(plant.sign), plant.k_atg, self.sample_time_s
            )
        except (OverflowError, ValueError):
            need = MAX_SUBSTEPS + 1
        if need > MAX_SUBSTEPS:
            raise ValueError(
                f"plant.k_atg: {plant.k_atg:g} makes the friction so stiff that RK4 needs "
                f"{need:.3g} substeps per sample (limit {MAX_SUBSTEPS}); use a smaller k_atg or "
                "sign: exact"
            )
        if plant.extended:  # the machine extensions: the extended plant's own bound
            need = plant.extended_substeps(self.sample_time_s, reference_speed(self.reference))
            if need > MAX_SUBSTEPS:
                raise ValueError(
                    f"plant: the machine extensions (lugre, actuator, two_mass) need {need} "
                    f"RK4 substeps per sample (limit {MAX_SUBSTEPS}); soften them"
                )
        if isinstance(plant.substeps, int) and plant.substeps < need:
            raise ValueError(
                f"plant.substeps: {plant.substeps} is below the RK4 stability bound "
                f"{need} for k_atg={plant.k_atg:g} (use 'auto')"
            )
        return self

    @model_validator(mode="after")
    def _fits_files_and_memory(self) -> ExperimentConfig:
        for index, ctrl in enumerate(self.controllers):
            if why := limits.name_problem(ctrl.label):
                raise ValueError(f"controllers.{index}.name: {why}")
        need = run_size.run_memory_bytes(
            self.duration_s, self.sample_time_s, streamed=self.scenario is None
        )
        samples = self.duration_s / self.sample_time_s
        run = f"duration_s: {self.duration_s:g} s at sample_time_s {self.sample_time_s:g} s is "
        if samples > limits.MAX_RUN_SAMPLES:
            most = f"a run holds at most {limits.MAX_RUN_SAMPLES:.3g}"
            raise ValueError(f"{run}{samples:.3g} samples; {most} (shorten the run)")
        if need > limits.RUN_MEMORY_BUDGET_BYTES:
            budget = f"the budget is {limits.RUN_MEMORY_BUDGET_BYTES / 2**30:g} GiB"
            raise ValueError(
                f"{run}{samples:.3g} samples, about {need / 2**30:.3g} GiB per run; {budget} "
                "(shorten the run)"
            )
        return self

    @model_validator(mode="after")
    def _reference_reachable(self) -> ExperimentConfig:
        if (problem := reference_problem(self)) is not None:
            raise ValueError(problem)
        return self


def controller_mapping(entry: object) -> object:
    """A controller entry given by its preset's name (``dfmrac``) as ``{preset: dfmrac}``."""
    return {"preset": entry} if isinstance(entry, str) else entry


def experiment_name(raw: dict, path: str | Path) -> str:
    """The experiment's ``name:``, else the file stem, held to the same rule
    (:func:`limits.name_problem`: a stem ``..`` would name ``results/`` itself)."""
    name = raw.get("name")
    if isinstance(name, str):
        return name
    stem = Path(path).stem
    why = limits.name_problem(stem)
    if why is not None:
        message = f"no 'name:' given and the file stem {why} (give the config a name)"
        raise ConfigError.at(str(path), None, message, ("name",))
    return stem
