"""Tuning config: the pydantic schema of ``configs/tune/*.yaml``.

A tuning names the controller being tuned (a preset, or a preset mapping; its baseline is
the controller as given, i.e. the gains of Table 12 unless the mapping overrides them),
the tunable parameters (dotted paths into that controller, or into the experiment's
``design.`` and ``dob.`` sections, each a :class:`~npmdm_cli.calibration.config.Bounded`
number), the training and the held-out scenarios with the machine models they run on, the
objective, the constraints and the optimiser (the calibration's
:class:`~npmdm_cli.calibration.config.OptimiserConfig`). Every model forbids unknown keys.

Example
-------
.. code-block:: yaml

    name: dfmrac_nominal
    controller: dfmrac
    parameters:
      gains.2: {bounds: [1.0e2, 1.0e4], scale: log}
      omega.2: {bounds: [0.5, 0.99]}
    training:
      - {config: sine_sweep, rows: [3, 6], models: [nominal]}
    held_out:
      - {config: table18_19_velocity_sweep, rows: [0, 4], models: [nominal]}
    objective: {rmse_weight: 1.0, max_error_weight: 1.0, aggregate: mean}
    constraints: {max_saturation_fraction: 0.05}
    optimiser: {method: least_squares, starts: 2, max_evaluations: 30, seed: 0}
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from npmdm_cli.calibration.config import Bounded, OptimiserConfig
from npmdm_cli.config.loader import load_validated
from npmdm_cli.models.parameters import Strict

Positive = Annotated[float, Field(gt=0)]
#: The experiment sections a tuning may change besides the controller: the LQR design
#: (Eq. 16-19) and the DOB (Section 1.4.7). They apply to the whole experiment.
EXPERIMENT_SECTIONS = ("design", "dob")
#: The model name of the nominal simulation (no machine-model overlay).
NOMINAL = "nominal"


class Scenario(Strict):
    """An experiment config run with the tuned controller on one or more models."""

    config: str = Field(
        description="experiment config: a path (relative to this file or the working "
        "directory) or the stem of a catalogue config, e.g. sine_sweep"
    )
    rows: list[Annotated[int, Field(ge=0)]] | None = Field(
        None, min_length=1, description="sweep points by position (0-based); default all"
    )
    models: list[str] = Field(
        default_factory=lambda: [NOMINAL],
        min_length=1,
        description="nominal, a machine model (npmdm models) or an ensemble (its members)",
    )
    set: dict[str, Any] = Field(
        default_factory=dict,
        description="dotted path -> value set in this experiment (e.g. a shorter duration_s)",
    )
    weight: Positive = 1.0


class ObjectiveConfig(Strict):
    """Weighted mean of log10 RMSE and log10 max error (nm) over the runs, per model, then
    aggregated over the models (:mod:`npmdm_cli.tuning.objective`)."""

    rmse_weight: float = Field(1.0, ge=0)
    max_error_weight: float = Field(1.0, ge=0)
    aggregate: Literal["mean", "worst", "quantile"] = Field(
        "mean", description="over models / ensemble members: mean, worst, or the q-quantile"
    )
    q: float = Field(0.9, gt=0, lt=1, description="the quantile of aggregate: quantile")
    failed_penalty_log10: Positive = Field(
        6.0, description="a failed run counts as this log10 error in nm (6: 1 mm)"
    )
    constraint_penalty_log10: Positive = Field(
        1.0, description="added per violated constraint, times (1 + its relative excess)"
    )

    @model_validator(mode="after")
    def _some_weight(self) -> ObjectiveConfig:
        if self.rmse_weight + self.max_error_weight <= 0:
            raise ValueError("rmse_weight and max_error_weight are both 0: nothing to minimise")
        return self


class WeightGrowth(Strict):
    """``w_norm_max`` on a drift scenario at most ``max_ratio`` times the baseline's."""

    config: str
    rows: list[Annotated[int, Field(ge=0)]] | None = Field(None, min_length=1)
    set: dict[str, Any] = Field(default_factory=dict)
    max_ratio: Positive


class Margins(Strict):
    """Gain and phase margin of the loop broken at the plant input (:mod:`.margins`):
    ``state_feedback``, ``k~' (sI - A~)^-1 B~ e^{-s T_d}``, or ``kernel``, the sampled loop
    with the differentiator, the DOB of Eq. (32)-(34) and an actuator lag ``lag_s``."""

    gain_db: float = Field(6.0, ge=0)
    phase_deg: float = Field(30.0, ge=0, lt=180)
    loop: Literal["state_feedback", "kernel"] = "state_feedback"
    lag_s: float | None = Field(
        None, ge=0, le=1.0, description="tau_a of the loop (kernel); default: the plant's own"
    )

    @model_validator(mode="after")
    def _lag_needs_kernel(self) -> Margins:
        if self.lag_s is not None and self.loop != "kernel":
            raise ValueError(
                "lag_s: only the loop 'kernel' has an actuator lag (give loop: kernel)"
            )
        return self


class Constraints(Strict):
    """What a tuned point must satisfy; a failed run is always a violation."""

    max_saturation_fraction: float | None = Field(
        None, ge=0, le=1, description="of every training run's metric window"
    )
    weight_growth: WeightGrowth | None = None
    margins: Margins | None = None
    positive_definite: bool = Field(True, description="Lyapunov P of Eq. (44) > 0")


class TuningConfig(Strict):
    """A tuning: what ``npmdm tune CONFIG`` reads."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    description: str = ""
    controller: str | dict[str, Any] = Field(
        description="the preset being tuned, or a controller mapping with its preset"
    )
    parameters: dict[str, Bounded] = Field(min_length=1)
    training: list[Scenario] = Field(min_length=1)
    held_out: list[Scenario] = Field(default_factory=list)
    objective: ObjectiveConfig = ObjectiveConfig()
    constraints: Constraints = Constraints()
    optimiser: OptimiserConfig = OptimiserConfig()
    overlay: str | None = Field(
        None,
        description="where the tuned overlay goes, relative to this file (default: "
        "RESULTS/<name>/<name>.yaml beside tune.json)",
    )

    @model_validator(mode="after")
    def _integers_need_de(self) -> TuningConfig:
        ints = [k for k, p in self.parameters.items() if p.integer]
        if ints and self.optimiser.method != "differential_evolution":
            raise ValueError(
                f"parameters {ints} are integers: use optimiser.method differential_evolution"
            )
        return self

    @model_validator(mode="after")
    def _held_out_unseen(self) -> TuningConfig:
        seen = {(s.config, tuple(s.rows or ())) for s in self.training}
        if self.constraints.weight_growth is not None:
            wg = self.constraints.weight_growth
            seen.add((wg.config, tuple(wg.rows or ())))
        for i, s in enumerate(self.held_out):
            if (s.config, tuple(s.rows or ())) in seen:
                raise ValueError(
                    f"held_out.{i}: {s.config} (rows {s.rows or 'all'}) is also a training "
                    "or constraint scenario; held-out scenarios must be unseen"
                )
        return self

    def preset(self) -> str:
        """The preset being tuned."""
        c = self.controller
        return c if isinstance(c, str) else str(c.get("preset"))


def read_tuning(path: Path) -> tuple[TuningConfig, dict]:
    """Read and validate a tuning config's schema; every problem is a one-line ConfigError.

    :func:`npmdm_cli.tuning.paths.load_tuning` adds the check of the parameter paths
    against the controller (they need the resolved preset).

    Returns
    -------
    (TuningConfig, dict)
        The config and the loader's line map (for messages that name a line).
    """
    cfg, lines, _ = load_validated(path, TuningConfig, "tuning config")
    return cfg, lines


def overlay_path(cfg: TuningConfig, source: Path, results_root: Path) -> Path:
    """The tuned overlay: ``overlay`` (relative to the tuning config) or
    ``RESULTS/<name>/<name>.yaml`` beside tune.json."""
    if cfg.overlay:
        p = Path(cfg.overlay)
        return p if p.is_absolute() else Path(source).parent / p
    return Path(results_root) / cfg.name / f"{cfg.name}.yaml"
