"""Controller overlays: a tuned controller that ``npmdm run --controller-overlay FILE`` applies.

An overlay names one controller mapping (its ``preset`` and the tuned keys) and the
experiment paths tuned with it; every controller entry of that preset takes the overlay's
keys over its own, and the experiment paths are set before any ``--set`` (their order with a
machine model's settings: :func:`npmdm_cli.calibration.run_setup.tuned_experiment`).
``tuned`` records how the values were found (written by ``npmdm tune``); nothing reads it
back. The format and an example are in ``docs/tuning.md``.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError

from npmdm_cli.config.errors import ConfigError, format_validation_error
from npmdm_cli.config.limits import NAME_RE
from npmdm_cli.config.overrides import (
    PathError,
    set_path,
)
from npmdm_cli.config.schema import controller_mapping
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.models.parameters import Strict


class ControllerOverlay(Strict):
    """A tuned controller and the experiment paths tuned with it."""

    name: str = Field(pattern=f"^{NAME_RE.pattern}$")
    status: Literal["tuned", "interrupted"] = "tuned"
    description: str = ""
    controller: dict[str, Any] = Field(description="a controller mapping with its preset")
    experiment: dict[str, Any] = Field(default_factory=dict, description="dotted path -> value")
    tuned: dict[str, Any] = Field(default_factory=dict, description="how it was tuned")

    def preset(self) -> str:
        """The preset whose entries the overlay replaces."""
        return str(self.controller.get("preset"))


def read_controller_overlay(path: Path) -> ControllerOverlay:
    """Load and validate a controller overlay; every problem is one ConfigError line."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError([f"--controller-overlay {path}: no such file"])
    raw, lines = load_yaml(path)
    try:
        ov = ControllerOverlay.model_validate(raw)
    except ValidationError as exc:
        problems = format_validation_error(exc, str(path), lines, data=raw)
        raise ConfigError(["; ".join(problems)]) from None
    if not isinstance(ov.controller.get("preset"), str):
        raise ConfigError([f"{path}: controller: needs its preset (e.g. preset: dfmrac)"])
    return ov


def _preset_of(entry: Any) -> Any:
    return (controller_mapping(entry) or {}).get("preset")


def experiment_sets(ov: ControllerOverlay) -> list[str]:
    """The overlay's experiment paths as ``--set KEY=VALUE`` items (JSON is YAML flow).

    Given after a machine model's settings, they restore the tuned values where the model
    sets the same path: ``npmdm tune`` applied the model first and tuned on top of it.
    """
    return [f"{key}={json.dumps(value)}" for key, value in ov.experiment.items()]


def runs_preset(raw: dict | None, preset: str) -> bool:
    """Whether the experiment mapping ``raw`` has a controller entry of ``preset``."""
    return any(_preset_of(c) == preset for c in (raw or {}).get("controllers") or [])


def apply_controller_overlay(raw: dict, ov: ControllerOverlay, source: Path) -> list[str]:
    """Replace, in the experiment mapping ``raw``, the keys of every controller entry of the
    overlay's preset and set its experiment paths, in place; returns one line per change.

    Raises
    ------
    ConfigError
        The experiment runs no controller of that preset, or an experiment path is invalid.
    """
    ctrls = raw.get("controllers") or []
    hits = [i for i, c in enumerate(ctrls) if _preset_of(c) == ov.preset()]
    if not hits:
        have = ", ".join(str(_preset_of(c)) for c in ctrls) or "none"
        raise ConfigError(
            [f"--controller-overlay {source}: the experiment runs no {ov.preset()} controller "
             f"(it runs {have})"]
        )  # fmt: skip
    for i in hits:
        entry = dict(controller_mapping(ctrls[i]))
        entry.update(copy.deepcopy(ov.controller))
        ctrls[i] = entry
    raw["controllers"] = ctrls
    for key, value in ov.experiment.items():
        try:
            set_path(raw, key, value)
        except PathError as exc:
            raise ConfigError([f"{source}: experiment.{key}: {exc}"]) from None
    tuned = sorted(k for k in ov.controller if k != "preset")
    lines = [f"controller overlay {ov.name} ({ov.status}): {ov.preset()} {', '.join(tuned)}"]
    lines += [f"  {k} = {v!r}" for k, v in ov.experiment.items()]
    return lines
