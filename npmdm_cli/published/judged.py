"""Which experiments a verdict may judge: only those run as the catalogue gives them.

A published table is held against the experiment that reproduces its set-up (the
catalogue of ``npmdm reproduce``, the thesis's durations, windows and parameters). A run of
the same experiment with ``--set`` overrides, a machine model's overlay, or a config that
no longer resolves to the catalogue's (a shorter duration, another metric window) is
still reported on its own page, but the verdict and the claims leave it out and say why in
one line: ``not judged: table02_sine_sim ran with --set duration_s=0.5``.

An experiment is judged when its manifest records no override, the nominal model, and,
given the catalogue's folder, its resolved config equals the catalogue's (the
``description`` aside); an experiment that is not in the catalogue is then not judged
either (its set-up is not one the thesis published).

The runs of ``npmdm reproduce --model M`` (``models/M/``) are judged under that model: the
caller names the model it expects, and an experiment is then judged when its manifest
records that model, no override beyond the model's own (:func:`model_sets`, the model's
values put in as ``--set``) and, given the catalogue, the catalogue's config with the
model's values. A run under any other model, with a tuned controller or with a ``--set`` of
its own stays out, as under the nominal model.
"""

from __future__ import annotations

import functools
from pathlib import Path

from npmdm_cli.config.errors import short_repr

__all__ = ["catalogue_reference", "config_differences", "model_sets", "not_judged"]

#: Resolved-config fields that change no result (left out of the comparison).
IGNORED_FIELDS: frozenset[str] = frozenset({"description"})

#: At most this many differing fields are named in a reason.
MAX_NAMED = 3


def _flatten(value, prefix: str = "") -> dict[str, object]:
    """A nested mapping as dotted keys -> leaves; a list of mappings by index (a
    controller's entry), a list of numbers is one leaf (a gain vector)."""
    if isinstance(value, list) and any(isinstance(v, dict) for v in value):
        value = {str(i): v for i, v in enumerate(value)}
    if not isinstance(value, dict):
        return {prefix: value}
    out: dict[str, object] = {}
    for k, v in value.items():
        out.update(_flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


def config_differences(resolved: dict, reference: dict) -> list[str]:
    """``key=value`` of each field of ``resolved`` that differs from ``reference``.

    Examples
    --------
    >>> config_differences({"duration_s": 0.5, "plant": {"k": 1}}, {"duration_s": 4.0,
    ...     "plant": {"k": 1}})
    ['duration_s=0.5']
    """
    mine, theirs = _flatten(resolved), _flatten(reference)
    out = []
    for key in sorted(set(mine) | set(theirs)):
        if key.split(".", 1)[0] in IGNORED_FIELDS:
            continue
        if mine.get(key, "<unset>") != theirs.get(key, "<unset>"):
            out.append(f"{key}={short_repr(mine.get(key, '<unset>'))}")
    return out


@functools.lru_cache(maxsize=64)
def _reference(path: Path, mtime_ns: int, sets: tuple[str, ...] = ()) -> dict | None:
    # late: the report reads a catalogue config only when it has one to compare
    from pydantic import ValidationError

    from npmdm_cli.config.errors import ConfigError
    from npmdm_cli.config.overrides import apply_override, parse_set_option
    from npmdm_cli.config.schema import ExperimentConfig
    from npmdm_cli.config.yaml import load_yaml
    from npmdm_cli.study.experiment import resolved_config  # what a manifest records

    try:
        raw, _ = load_yaml(path)
        for item in sets:
            apply_override(raw, *parse_set_option(item))
        return resolved_config(ExperimentConfig.model_validate(raw))
    except (OSError, ValueError, ValidationError, ConfigError):
        return None


def catalogue_reference(
    catalogue: Path | None, experiment: str, sets: list[str] | None = None
) -> dict | None | bool:
    """The catalogue's resolved config of ``experiment`` (with the ``--set`` items ``sets``,
    a model's values, applied).

    Returns None when no catalogue is given (nothing to compare), False when the
    catalogue has no such experiment, else the resolved config, as ``run`` records it
    (:func:`npmdm_cli.study.experiment.resolved_config`).
    """
    if catalogue is None:
        return None
    path = Path(catalogue) / f"{experiment}.yaml"
    if not path.is_file():
        return False
    ref = _reference(path.resolve(), path.stat().st_mtime_ns, tuple(sets or ()))
    return False if ref is None else ref


def model_sets(model: dict, experiment: str) -> list[str]:
    """The ``--set KEY=VALUE`` items a machine model puts into ``experiment``.

    ``model`` is the model as a manifest records it (``plant``, ``implementation`` and
    ``only``, :func:`npmdm_cli.calibration.registry.model_record`). The items are those of
    :func:`npmdm_cli.calibration.output.overlay_sets`: a key with ``only`` applies only in
    the experiments listed, a tagged key ``PATH@TAG`` (always with ``only``) sets ``PATH``
    there in place of the plain key, and each value is written as its ``repr``.

    Examples
    --------
    >>> m = {"plant": {"a": 1.0, "b@x": 2.0}, "implementation": {}, "only": {"b@x": ["e"]}}
    >>> model_sets(m, "e"), model_sets(m, "f")
    (['a=1.0', 'b=2.0'], ['a=1.0'])
    """
    values = {**(model.get("plant") or {}), **(model.get("implementation") or {})}
    only = model.get("only") or {}
    plain, tagged = {}, {}
    for key, value in values.items():
        scope = only.get(key)
        if "@" in key:
            if scope and experiment in scope:
                tagged[key.split("@", 1)[0]] = value
        elif scope is None or experiment in scope:
            plain[key] = value
    return [f"{k}={v!r}" for k, v in {**plain, **tagged}.items()]


def not_judged(
    manifest: dict, catalogue: Path | None = None, expected_model: str | None = None
) -> str | None:
    """Why the experiment of ``manifest`` stays out of the verdict, or None if it is judged.

    Parameters
    ----------
    manifest : dict
        The experiment's ``manifest.json``.
    catalogue : pathlib.Path, optional
        The folder of the catalogue configs; given, the manifest's resolved config must
        equal the catalogue's (with the expected model's values) and an experiment not in
        it is not judged.
    expected_model : str, optional
        The model the verdict is under (``reproduce --model M`` judges ``models/M/`` under
        ``M``); default the nominal one. The model's own overrides (:func:`model_sets`) are
        then no ``--set`` of the run's.

    Examples
    --------
    >>> not_judged({"experiment": "table02_sine_sim", "overrides": ["duration_s=0.5"]})
    'table02_sine_sim ran with --set duration_s=0.5'
    >>> not_judged({"experiment": "table02_sine_sim", "overrides": []}) is None
    True
    >>> m = {"experiment": "t", "overrides": ["a=1.0"], "model": {"name": "m", "plant": {"a": 1.0}}}
    >>> not_judged(m), not_judged(m, expected_model="m")
    ('t ran under the machine model m', None)
    """
    name = str(manifest.get("experiment", "?"))
    model = manifest.get("model")
    model = model if isinstance(model, dict) else {}
    model_name = str(model.get("name", "nominal"))
    expected = expected_model or "nominal"
    if model_name != expected:
        ran = "the nominal model" if model_name == "nominal" else f"the machine model {model_name}"
        return f"{name} ran under {ran}" + ("" if expected == "nominal" else f", not {expected}")
    tuned = manifest.get("controller_overlay")
    if tuned:
        return f"{name} ran with the tuned controller {tuned} (--controller-overlay)"
    own = model_sets(model, name) if model else []
    sets = [str(s) for s in manifest.get("overrides") or [] if str(s) not in own]
    if sets:
        return f"{name} ran with " + " ".join(f"--set {s}" for s in sets)
    ref = catalogue_reference(catalogue, name, own)
    if ref is False:
        return f"{name} is not a catalogue experiment (`npmdm reproduce` runs those)"
    resolved = manifest.get("resolved_config")
    if isinstance(ref, dict) and isinstance(resolved, dict):
        diff = config_differences(resolved, ref)
        if diff:
            more = len(diff) - MAX_NAMED
            named = ", ".join(diff[:MAX_NAMED]) + (f" and {more} more" if more > 0 else "")
            return f"{name} ran with a config that differs from the catalogue's: {named}"
    return None
