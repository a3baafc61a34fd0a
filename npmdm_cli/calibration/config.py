"""Calibration config: the pydantic schema of ``configs/calibration/*.yaml``.

A calibration declares the free parameters (dotted paths into an experiment config, with
bounds and a linear or log scale), the experiments and published cells to fit, the
objective's weights, the optimiser and its budget. Every model forbids unknown keys
(:class:`npmdm_cli.models.parameters.Strict`). A free parameter is any dotted path that the
experiment schema (:class:`npmdm_cli.config.schema.ExperimentConfig`) knows, so a new model
option is a new calibration knob without a code change here.

Example
-------
.. code-block:: yaml

    name: machine
    protocol: machine
    parameters:
      sensor.noise_std_m: {bounds: [1.0e-10, 1.0e-9], scale: log, initial: 5.0e-10}
      plant.k_atg: {bounds: [30, 1000], scale: log}
    experiments:
      - {config: sine_sweep, tables: [4, 5], controllers: [pi_sfc, old_mrac_machine]}
    optimiser: {method: least_squares, starts: 2, max_evaluations: 40, seed: 0}
"""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from npmdm_cli.calibration.folds import fold_problem
from npmdm_cli.calibration.protocol import FOLDS
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.errors import valid_keys_from_model as _valid_keys_from_model
from npmdm_cli.config.loader import load_validated
from npmdm_cli.config.overrides import param_path
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models.parameters import Strict

Metric = Literal["max_error_nm", "rmse_nm"]
#: A published table number, or ``"fig60"`` for the two DFMRAC runs of Figure 60.
TableId = int | Literal["fig60"]
Positive = Annotated[float, Field(gt=0)]

#: Top-level keys of an experiment that define the experiment (what was measured, how
#: long, with which controllers), not the model of the machine: never free parameters.
EXPERIMENT_KEYS = (
    "name",
    "description",
    "table",
    "sample_time_s",
    "duration_s",
    "controllers",
    "reference",
    "metrics",
    "sweep",
    "traces",
    "seed",
)

#: Paths inside :data:`EXPERIMENT_KEYS` that the thesis leaves open, so that a calibration
#: may fit them: the limit law, profile shape, waypoints and dwells of the step references
#: (Section 5.2 gives only their maximum velocity) and the metric window (Eq. 35-36 define
#: none). ``protocol: machine_baseline`` fits them on the baseline columns.
OPEN_EXPERIMENT_KEYS = (
    "reference.scaling",
    "reference.a_max_m_s2",
    "reference.j_max_m_s3",
    "reference.profile",
    "reference.waypoints_m",
    "reference.dwell_s",
    "metrics.window_s",
)


class Bounded(Strict):
    """A number an optimiser moves: bounds, scale and an optional start value (also the
    tunable parameters of :mod:`npmdm_cli.tuning.config`)."""

    bounds: tuple[float, float] = Field(description="[low, high], low < high")
    scale: Literal["linear", "log"] = Field(
        "linear", description="log: the optimiser moves log10 of the value (bounds > 0)"
    )
    initial: float | None = Field(None, description="first start (default: the bounds' centre)")
    integer: bool = Field(
        False, description="round to an integer (e.g. a delay in samples); differential_evolution"
    )

    @model_validator(mode="after")
    def _bounds(self) -> Bounded:
        lo, hi = self.bounds
        if not lo < hi:
            raise ValueError(f"bounds: low ({lo:g}) must be < high ({hi:g})")
        if self.scale == "log" and lo <= 0:
            raise ValueError(f"bounds: a log scale needs positive bounds (low is {lo:g})")
        if self.initial is not None and not lo <= self.initial <= hi:
            raise ValueError(f"initial: {self.initial:g} is outside the bounds [{lo:g}, {hi:g}]")
        return self


class FreeParameter(Bounded):
    """One free parameter of a calibration: a :class:`Bounded` number at a config path."""

    only: list[str] | None = Field(
        None,
        description="set it only in these experiments (their `config` entries); default all "
        "(e.g. a noise level that must stay 0 in the noise-free Table 2). A key PATH@TAG "
        "(needs `only`) sets PATH in those experiments instead of the key PATH: one path, "
        "a value per test series",
    )

    also: list[str] = Field(
        default_factory=list,
        description="further config paths set to the same value (one free number for "
        "several keys, e.g. one gain scale for a law and its unknown-input variant)",
    )


class FitExperiment(Strict):
    """One experiment and the published cells of it that enter the objective."""

    config: str = Field(
        description="experiment config: a path (relative to this file or the working "
        "directory) or the stem of a catalogue config, e.g. sine_sweep"
    )
    tables: list[TableId] = Field(min_length=1, description="published tables to fit")
    controllers: list[str] = Field(min_length=1, description="published columns (presets)")
    metrics: list[Metric] | None = Field(
        None, min_length=1, description="default: every metric the tables print"
    )
    rows: list[str] | None = Field(None, description="row labels as printed; default all rows")
    weight: Positive = 1.0


class ObjectiveConfig(Strict):
    """Weighted mean of squared log10(simulated / published) over the training cells."""

    metric_weights: dict[Metric, Positive] = Field(
        default_factory=dict, description="per metric; default 1"
    )
    failed_penalty_log10: Positive = Field(
        3.0,
        description="a cell whose run failed (diverged) counts as this |log10 ratio| "
        "(3: a factor 1000)",
    )


#: Upper bounds of the optimiser's options: each evaluation simulates every training run
#: (seconds to minutes), so these are far beyond any fit and refuse only typing errors
#: before they allocate (a start or a population member is a vector held in memory).
MAX_EVALUATIONS = 1_000_000
MAX_STARTS = 10_000
MAX_POPSIZE = 1_000
MAX_PROFILE_POINTS = 10_000


class OptimiserConfig(Strict):
    """scipy.optimize: multi-start least_squares or differential_evolution, with a budget."""

    method: Literal["least_squares", "differential_evolution"] = "least_squares"
    max_evaluations: int = Field(
        100, ge=1, le=MAX_EVALUATIONS, description="objective evaluations in total"
    )
    starts: int = Field(
        3, ge=1, le=MAX_STARTS, description="least_squares starts (Latin hypercube after #1)"
    )
    seed: int = Field(0, ge=0, lt=2**32, description="seed of the starts and of DE (32 bits)")
    fd_step: float = Field(
        0.02, gt=0, le=0.5, description="finite-difference step in unit-scaled coordinates"
    )
    popsize: int = Field(
        8, ge=2, le=MAX_POPSIZE, description="differential_evolution population per parameter"
    )
    tolerance: Positive = Field(1e-3, description="least_squares ftol/xtol, DE tol")


class IdentifiabilityConfig(Strict):
    """What is computed at the optimum."""

    jacobian: bool = Field(True, description="singular values of the scaled Jacobian")
    profile_points: int = Field(
        0, ge=0, le=MAX_PROFILE_POINTS, description="points of each 1-D objective profile"
    )
    profile_refit: bool = Field(
        False,
        description="at each profile point re-fit the other parameters (a profile, not a slice)",
    )
    profile_budget: int = Field(
        30, ge=1, description="least_squares evaluations per re-fitted profile point"
    )


class CrossValidation(Strict):
    """Cross-validation by experiment (:mod:`npmdm_cli.calibration.folds`).

    Each fold is fitted on the training cells of the other folds and predicts its own;
    then, with ``refit_all``, one fit on every fold gives the model ``--model`` runs.
    """

    folds: dict[str, list[TableId]] = Field(
        default_factory=lambda: {k: list(v) for k, v in FOLDS.items()},
        description="fold name -> published tables (default: the six experiment groups of "
        "Tables 4-9 and 14-19)",
    )
    looked_at: list[str] = Field(
        default_factory=list,
        description="folds this structure was formed by looking at: left out of its scores",
    )
    starts: int | None = Field(None, ge=1, le=MAX_STARTS, description="starts per fold")
    max_evaluations: int | None = Field(
        None, ge=1, le=MAX_EVALUATIONS, description="budget per fold (default: optimiser's)"
    )
    refit_all: bool = Field(True, description="after the folds, fit on every fold (the model)")

    @model_validator(mode="after")
    def _folds(self) -> CrossValidation:
        if len(self.folds) < 2:
            raise ValueError("folds: a cross-validation needs at least two folds")
        seen: dict = {}
        for name, tables in self.folds.items():
            if not tables:
                raise ValueError(f"folds.{name}: names no table")
            for t in tables:
                if t in seen:
                    raise ValueError(f"folds.{name}: table {t} is also in fold {seen[t]}")
                seen[t] = name
        bad = sorted(set(self.looked_at) - set(self.folds))
        if bad:
            raise ValueError(f"looked_at: {bad} are not folds ({sorted(self.folds)})")
        return self


class CalibrationConfig(Strict):
    """A calibration: what ``npmdm calibrate CONFIG`` reads."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    description: str = ""
    protocol: Literal["machine", "machine_baseline", "machine_all", "thesis_simulation"]
    parameters: dict[str, FreeParameter] = Field(min_length=1)
    # bool first: pydantic's smart union would read ``false`` as the float 0.0.
    fixed: dict[str, bool | float | int | str] = Field(
        default_factory=dict,
        description="dotted path -> value, set in every training and hold-out run and "
        "written into the overlay (a model option held fixed, e.g. plant.friction_model)",
    )
    experiments: list[FitExperiment] = Field(min_length=1)
    objective: ObjectiveConfig = ObjectiveConfig()
    optimiser: OptimiserConfig = OptimiserConfig()
    identifiability: IdentifiabilityConfig = IdentifiabilityConfig()
    cross_validation: CrossValidation | None = Field(
        None, description="fit each fold on the others and predict it (the predictive score)"
    )
    overlay: str | None = Field(
        None,
        description="where the fitted overlay goes, relative to this file (default: "
        "RESULTS/<name>/<name>.yaml beside calibration.json)",
    )

    @model_validator(mode="after")
    def _only_names_experiments(self) -> CalibrationConfig:
        names = {e.config for e in self.experiments}
        for key, p in self.parameters.items():
            bad = sorted(set(p.only or []) - names)
            if bad:
                raise ValueError(f"parameters.{key}.only: {bad} are not experiments' config")
        return self

    @model_validator(mode="after")
    def _tagged_keys_scoped(self) -> CalibrationConfig:
        seen: dict[str, set[str]] = {}
        for key, p in self.parameters.items():
            if "@" not in key:
                continue
            if not p.only:
                raise ValueError(f"parameters.{key}: a key PATH@TAG needs `only:`")
            path = param_path(key)
            both = sorted(seen.setdefault(path, set()) & set(p.only))
            if both:
                raise ValueError(f"parameters.{key}: {path} has two values in {both}")
            seen[path] |= set(p.only)
        return self

    @model_validator(mode="after")
    def _every_fold_has_something_to_fit(self) -> CalibrationConfig:
        cv = self.cross_validation
        if cv is None:
            return self
        problem = fold_problem({k: tuple(v) for k, v in cv.folds.items()}, self)
        if problem:
            raise ValueError(problem)
        return self

    @model_validator(mode="after")
    def _fixed_not_free(self) -> CalibrationConfig:
        both = sorted(set(self.fixed) & set(self.parameters))
        if both:
            raise ValueError(f"fixed: {both} are also free parameters")
        taken = {param_path(k) for k in self.parameters} | set(self.fixed)
        for key, p in self.parameters.items():
            if "@" in key and p.also:
                raise ValueError(f"parameters.{key}: a key PATH@TAG cannot have `also`")
            clash = sorted(set(p.also) & taken)
            if clash:
                raise ValueError(f"parameters.{key}.also: {clash} are set elsewhere already")
            taken |= set(p.also)
        return self

    @model_validator(mode="after")
    def _integers_need_de(self) -> CalibrationConfig:
        ints = [k for k, p in self.parameters.items() if p.integer]
        if ints and self.optimiser.method != "differential_evolution":
            raise ValueError(
                f"parameters {ints} are integers: use optimiser.method differential_evolution"
            )
        return self


def also_paths(cfg: CalibrationConfig) -> dict[str, list[str]]:
    """Parameter key -> the further paths its ``also`` sets (only keys that have some)."""
    return {k: list(p.also) for k, p in cfg.parameters.items() if p.also}


def with_also(cfg: CalibrationConfig, values: dict[str, Any]) -> dict[str, Any]:
    """``values`` (by parameter key) with every ``also`` path set to its key's value."""
    out = dict(values)
    for key, paths in also_paths(cfg).items():
        if key in values:
            out.update((p, values[key]) for p in paths)
    return out


def _valid_keys() -> dict[tuple, list[str]]:
    return _valid_keys_from_model(ExperimentConfig)


def check_path(path: str) -> str | None:
    """Why ``path`` cannot be a free parameter (None if it can).

    A valid path names a leaf of :class:`ExperimentConfig` (numeric indices into lists are
    allowed) outside the experiment's own definition (:data:`EXPERIMENT_KEYS`), or one of
    the open unknowns inside it (:data:`OPEN_EXPERIMENT_KEYS`).
    """
    parts = path.split(".")
    if not all(parts):
        return "empty path component"
    open_key = any(path == k or path.startswith(k + ".") for k in OPEN_EXPERIMENT_KEYS)
    if parts[0] in EXPERIMENT_KEYS and not open_key:
        return f"{parts[0]!r} defines the experiment, not the model; it cannot be fitted"
    return unknown_key(path, _valid_keys())


def unknown_key(path: str, keys: dict[tuple, list[str]]) -> str | None:
    """Why the dotted ``path`` names no value of a schema (None if it does).

    ``keys`` is :func:`npmdm_cli.config.errors.valid_keys_from_model` of the schema; a
    numeric component indexes a list, an unknown one gets "did you mean".
    """
    parts = path.split(".")
    if not all(parts):
        return "empty path component"
    cur: tuple = ()
    for i, part in enumerate(parts):
        if part in keys.get(cur, []):
            cur += (part,)
        elif part.isdigit() and (cur + ("*",)) in keys:
            cur += ("*",)
        elif part.isdigit() and cur not in keys and i > 0:
            cur += ("*",)  # an index into a list of numbers (e.g. plant.saturation.0)
        elif not part.isdigit() and cur not in keys and (cur + ("*",)) in keys:
            cur += ("*",)  # a mapping's key (controller_defaults.<preset>; pydantic checks it)
        else:
            valid = keys.get(cur, [])
            near = difflib.get_close_matches(part, valid, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            where = ".".join(parts[:i]) or "the top level"
            return f"unknown key {part!r} in {where}{hint}"
    if cur in keys:
        return f"{path!r} is a section, not a value"
    return None


def load_calibration(path: Path) -> tuple[CalibrationConfig, dict]:
    """Read and validate a calibration config; every problem is a one-line ConfigError.

    Returns
    -------
    (CalibrationConfig, dict)
        The config and the loader's line map (for messages that name a line).
    """
    path = Path(path)
    cfg, lines, _ = load_validated(path, CalibrationConfig, "calibration config")
    problems = []
    alsos = [a for p in cfg.parameters.values() for a in p.also]
    for section, keys in (("parameters", cfg.parameters), ("fixed", cfg.fixed), ("also", alsos)):
        for key in keys:
            why = check_path(param_path(key) if section == "parameters" else key)
            if why is not None:
                line = lines.get((section, key))
                where = f"{path}:{line}" if line is not None else str(path)
                problems.append(f"{where}: {section}.{key}: {why}")
    if problems:
        raise ConfigError(problems)
    return cfg, lines


def overlay_path(cfg: CalibrationConfig, source: Path, results_root: Path) -> Path:
    """Where the calibration's overlay lives: ``overlay`` (relative to the calibration
    config) or, by default, ``RESULTS/<name>/<name>.yaml`` beside calibration.json: never
    beside an arbitrary config."""
    if cfg.overlay:
        p = Path(cfg.overlay)
        return p if p.is_absolute() else Path(source).parent / p
    return Path(results_root) / cfg.name / f"{cfg.name}.yaml"
