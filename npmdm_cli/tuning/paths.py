"""Tunable paths: dotted keys into the tuned controller or the experiment's design and DOB.

A key whose first component is ``design`` or ``dob`` (:data:`~.config.EXPERIMENT_SECTIONS`)
sets that path in every scenario's experiment (the LQR weights of Eq. 18-19, the DOB
cutoff of Eq. 33); any other key is a path inside the controller's mapping: ``gains.<i>``
(the Gamma or K diagonal of Table 12), ``omega.<i>`` (Omega_1 of Eq. 103), a law's own
parameter, ``anti_windup.gain``, ... The controller's mapping is first materialised with
its preset's full ``gains`` and ``omega`` lists, so that an index sets one entry. Nothing
here knows the laws' fields: a path is valid when the law's schema has it
(:func:`~npmdm_cli.calibration.config.unknown_key`) and the value at each bound validates.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter, ValidationError

from npmdm_cli.calibration.config import check_path, unknown_key
from npmdm_cli.config.errors import ConfigError, valid_keys_from_model
from npmdm_cli.config.overrides import PathError, set_path
from npmdm_cli.control.laws import MODULES, ControllerConfig, law_of
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.tuning.config import EXPERIMENT_SECTIONS, TuningConfig, read_tuning

_ADAPTER: TypeAdapter = TypeAdapter(ControllerConfig)


def is_experiment_key(key: str) -> bool:
    """Whether ``key`` is a path into the experiment (design, DOB), not the controller."""
    return key.split(".", 1)[0] in EXPERIMENT_SECTIONS


def value_at(data: Any, dotted: str) -> Any:
    """The value at ``dotted`` in a raw mapping (numeric parts index lists), None where
    there is none."""
    for part in dotted.split("."):
        if isinstance(data, dict):
            data = data.get(part)
        elif isinstance(data, list) and part.isdigit() and int(part) < len(data):
            data = data[int(part)]
        else:
            return None
    return data


def split_values(values: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """``(controller paths, experiment paths)`` of a parameter vector."""
    ctrl = {k: v for k, v in values.items() if not is_experiment_key(k)}
    return ctrl, {k: v for k, v in values.items() if is_experiment_key(k)}


def base_controller(spec: str | dict[str, Any]) -> dict[str, Any]:
    """The controller's mapping with its preset's ``gains`` (and ``omega``) written out."""
    out = {"preset": spec} if isinstance(spec, str) else copy.deepcopy(dict(spec))
    preset = out.get("preset")
    if preset not in PRESETS:
        return out  # refused by validate_controller with the schema's message
    _, feats, gains, omega = PRESETS[preset]
    if "gains" not in out and gains:
        out["gains"] = list(gains)
    if law_of(out) == "derivative_free" and "omega" not in out:
        out["omega"] = list(omega) if omega is not None else [0.0] * len(feats)
    return out


def tuned_controller(base: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """``base`` with the controller paths of ``values`` set."""
    out = copy.deepcopy(base)
    for key, value in split_values(values)[0].items():
        set_path(out, key, value)
    return out


def validate_controller(mapping: dict[str, Any]) -> str | None:
    """Why the controller mapping is invalid (the schema's first message), or None."""
    try:
        _ADAPTER.validate_python(mapping)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = ".".join(str(p) for p in err["loc"][1:])  # [0] is the law's tag
        return f"{loc + ': ' if loc else ''}{err['msg']}"
    return None


def _law_keys(mapping: dict[str, Any]) -> dict[tuple, list[str]]:
    law = law_of(mapping)
    module = next(m for m in MODULES if m.NAME == law)
    return valid_keys_from_model(module.Config)


def check_parameters(cfg: TuningConfig, source: Path, lines: dict) -> None:
    """Every tunable path names a value, and each bound (the others as the baseline has
    them) gives a valid controller; a ConfigError with one line per problem otherwise.

    Experiment paths are checked as calibration's free parameters are
    (:func:`~npmdm_cli.calibration.config.check_path`); their bounds meet the scenario
    schemas when the evaluator is built.
    """

    def where(*key: str) -> str:
        line = lines.get(key)
        return f"{source}:{line}" if line is not None else str(source)

    base = base_controller(cfg.controller)
    why = validate_controller(base)
    if why is not None:
        raise ConfigError([f"{where('controller')}: controller: {why}"])
    keys = _law_keys(base)
    problems = []
    for key in cfg.parameters:
        why = check_path(key) if is_experiment_key(key) else unknown_key(key, keys)
        if why is not None:
            problems.append(f"{where('parameters', key)}: parameters.{key}: {why}")
    aw_kind = (base.get("anti_windup") or {}).get("kind", "none")
    for key in cfg.parameters:
        if key.startswith("anti_windup.gain") and aw_kind != "back_calculation":
            problems.append(
                f"{where('parameters', key)}: parameters.{key}: the controller's "
                f"anti_windup.kind is {aw_kind}, where the gain has no effect (give controller: "
                "{preset: ..., anti_windup: {kind: back_calculation}})"
            )
    if problems:
        raise ConfigError(problems)
    for key, spec in cfg.parameters.items():
        if is_experiment_key(key):
            continue
        for bound in spec.bounds:
            value = int(bound) if spec.integer else bound
            try:
                why = validate_controller(tuned_controller(base, {key: value}))
            except PathError as exc:
                why = str(exc)
            if why is not None:
                raise ConfigError(
                    [f"{where('parameters', key)}: parameters.{key}: bound {bound:g}: {why}"]
                )


def load_tuning(path: Path) -> tuple[TuningConfig, dict]:
    """:func:`~npmdm_cli.tuning.config.read_tuning` and :func:`check_parameters`: every
    problem is a one-line ConfigError."""
    cfg, lines = read_tuning(path)
    check_parameters(cfg, Path(path), lines)
    return cfg, lines
