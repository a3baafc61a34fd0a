"""``--set KEY=VALUE`` overrides and the one dotted-path setter of the project.

:func:`set_path` is the only code that writes a value at a dotted key path: ``--set``
(:func:`apply_override`) and the sweep expansion (:func:`npmdm_cli.study.matrix.expand`)
both call it, so a key means the same on the command line and in ``sweep:``. The path
rules are those of ``docs/usage.md`` ("``--set KEY=VALUE``"); an index into a list the
mapping leaves to its default writes that default out first (:func:`default_list`).
Which of a machine model's values an experiment takes, a key scoped to some experiments
(the overlay's ``only``) or tagged per test series (``PATH@TAG``), is :func:`scoped_values`:
the one rule of the calibration, of the ``--set`` items a model puts into a run and of the
verdict's reading of them back from a manifest.
"""

from __future__ import annotations

import re
from typing import Any

from pydantic import ValidationError
from ruamel.yaml.nodes import MappingNode, SequenceNode

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError, clip, format_path, matches, short_repr
from npmdm_cli.config.schema import ExperimentConfig, controller_mapping
from npmdm_cli.config.yaml import compose_and_construct

#: Mappings whose keys are dotted paths: ``--set sweep.product.a.b=[..]`` sets key ``a.b``.
DOTTED_KEY_MAPPINGS = {("sweep", "product"), ("sweep", "zip")}
#: A list index in a dotted path (``-1``: the last item).
INDEX = re.compile(r"-?[0-9]+")
#: A controller's lists that default to its preset's, by their place in ``law_features_gains``.
_PRESET_LISTS = {"features": 1, "gains": 2, "omega": 3}


class PathError(ValueError):
    """A dotted path that cannot be set; the message names the failing component."""


def parse_scalar(text: str) -> object:
    """One ``--set`` value by the rules of config files: a scalar or a flow list/dict.

    An empty value is ``None``. Invalid YAML, a block collection (``a: b``, almost always an
    unquoted string) or a lone comment (``#3``) is a :class:`ConfigError`.
    """
    shown = f"cannot parse value {short_repr(text)}"
    try:
        node, data, _ = compose_and_construct(text, "<value>")
    except ConfigError as exc:
        raise ConfigError([f"{shown}: {exc.problems[0].split(': ', 1)[-1]}"]) from None
    if node is None and text.strip():
        raise ConfigError(f"{shown}: it is only a YAML comment; quote it for a string")
    if isinstance(node, (MappingNode, SequenceNode)) and not node.flow_style:
        hint = "quote it for a string or use [..] / {..} flow syntax"
        raise ConfigError(f"{shown}: it reads as a YAML block collection; {hint}")
    return data


def parse_set_option(item: str) -> tuple[str, str]:
    """``(key, value)`` of a ``--set KEY=VALUE`` option, split at the first ``=``.

    A :class:`ConfigError` for no ``=`` or no key, a control character, or more than
    :data:`~npmdm_cli.config.limits.MAX_SET_CHARS` characters.
    """
    shown = clip(item)
    found = limits.control_character(item)
    if found is not None:
        raise ConfigError([f"--set {shown!r}: control character {found[2]} (remove it)"])
    if len(item) > limits.MAX_SET_CHARS:
        raise ConfigError(f"--set {shown}: longer than {limits.MAX_SET_CHARS:,} characters")
    key, sep, value = item.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"--set {shown}: expected KEY=VALUE")
    return key.strip(), value


def _describe(value: object) -> str:
    kind = "list" if isinstance(value, list) else type(value).__name__
    article = "an" if kind[0] in "aeiou" else "a"
    return f"{article} {kind} ({short_repr(value)})"


def _step(container: Any, part: str, where: tuple) -> Any:
    """The key or index ``part`` names in ``container`` (a list or a mapping)."""
    if isinstance(container, list):
        if not INDEX.fullmatch(part):
            raise PathError(f"{format_path(where)} is a list; {part!r} is not an index")
        index = int(part)
        if not -len(container) <= index < len(container):
            raise PathError(
                f"index {index} is out of range for {format_path(where)} (length {len(container)})"
            )
        return index % len(container)
    if INDEX.fullmatch(part) and part not in container and int(part) in container:
        return int(part)
    return part


def default_list(data: dict, path: tuple) -> list | None:
    """The list an experiment mapping ``data`` leaves at key ``path`` to its default, or None.

    ``data`` is validated as it stands (None if it is not valid) and the list read from the
    result: the schema's default (``design.q_lqr``: Table 11), the default a validator fills
    in (``metrics.window_s``) or a controller's preset's (``controllers.0.gains``).
    """
    try:
        node: Any = ExperimentConfig.model_validate(data)
    except ValidationError:
        return None
    for part in path:
        if isinstance(node, dict):
            node = node.get(part)
        elif isinstance(node, list | tuple):
            node = node[part] if isinstance(part, int) and part < len(node) else None
        else:
            value = getattr(node, part, None)
            if value is None and part in _PRESET_LISTS and hasattr(node, "law_features_gains"):
                value = node.law_features_gains()[_PRESET_LISTS[part]]
            node = value
    return list(node) if isinstance(node, list | tuple) else None


def set_path(data: dict, dotted_key: str, value: Any) -> tuple:
    """Set ``value`` (not copied) at ``dotted_key`` in the raw mapping ``data``, in place.

    Returns the key path set, list indices as non-negative ints (``controllers.-1.gains``:
    ``('controllers', 1, 'gains')``). An index into a list ``data`` leaves to its default
    (:func:`default_list`) sets an item of the default. A :class:`PathError` for an empty key
    or component, a path through a scalar, or a bad or out-of-range index.
    """
    if not dotted_key or not dotted_key.strip():
        raise PathError("empty key")
    parts = dotted_key.split(".")
    if any(not part for part in parts):
        raise PathError("empty path component")
    container: Any = data
    path: tuple = ()
    for depth, part in enumerate(parts):
        if isinstance(container, dict) and path in DOTTED_KEY_MAPPINGS:
            key: Any = ".".join(parts[depth:])
            container[key] = value
            return path + (key,)
        key = _step(container, part, path)
        if depth == len(parts) - 1:
            container[key] = value
            return path + (key,)
        child = container[key] if isinstance(container, list) else container.get(key)
        if child is None and INDEX.fullmatch(parts[depth + 1]):
            child = default_list(data, path + (key,))
        if child is None:
            child = {}
        elif isinstance(child, str) and matches(("controllers", "*"), path + (key,)):
            child = controller_mapping(child)
        if not isinstance(child, (dict, list)):
            raise PathError(
                f"cannot set {parts[depth + 1]!r} inside {format_path(path + (key,))}, "
                f"which is {_describe(child)}"
            )
        container[key] = child
        container, path = child, path + (key,)
    raise AssertionError("unreachable")  # pragma: no cover


def apply_override(
    data: dict, dotted_key: str, raw_value: str, lines: dict[tuple, int | str] | None = None
) -> tuple:
    """Apply one ``--set KEY=VALUE`` override to ``data`` in place; the key path set.

    ``raw_value`` is parsed by :func:`parse_scalar` and set by :func:`set_path`; their
    problems become ``"--set KEY: message"``. The ``lines`` of
    :func:`~npmdm_cli.config.yaml.load_yaml` at and below the key are replaced by the
    ``--set`` text, so that a problem with the value names the argument.
    """
    label = f"--set {clip(dotted_key)}"
    try:
        value = parse_scalar(raw_value)
    except ConfigError as exc:
        raise ConfigError([f"{label}: {exc.problems[0]}"]) from None
    try:
        path = set_path(data, dotted_key, value)
    except PathError as exc:
        raise ConfigError(f"{label}: {exc}") from None
    if lines is not None:
        for known in [k for k in lines if k[: len(path)] == path]:
            del lines[known]
        lines[path] = f"{label}={clip(raw_value)}"
    return path


def param_path(key: str) -> str:
    """The config path a parameter key sets: the key without its ``@TAG`` suffix."""
    return key.split("@", 1)[0]


def scoped_values(
    values: dict[str, Any],
    only: dict[str, list[str] | None],
    config: str | None,
    scope_plain: bool = True,
) -> dict[str, Any]:
    """The values that apply to experiment ``config``, keyed by config path.

    A plain key applies where its ``only`` lists ``config`` (or it has no ``only``; with
    ``scope_plain`` False or ``config`` None, everywhere). A tagged key ``PATH@TAG``
    applies only where its ``only`` lists ``config``, and then replaces the plain ``PATH``:
    e.g. a velocity feed-forward mismatch per test series (Tables 4/5 and 8/9 were measured
    on different days). A machine model's ``--set`` items in an experiment are these values
    (:func:`npmdm_cli.calibration.output.overlay_sets`,
    :func:`npmdm_cli.published.judged.model_sets`).

    Examples
    --------
    >>> scoped_values({"a": 1.0, "b": 2.0, "b@x": 3.0}, {"b@x": ["e"]}, "e")
    {'a': 1.0, 'b': 3.0}
    >>> scoped_values({"a": 1.0, "b": 2.0, "b@x": 3.0}, {"b@x": ["e"]}, "f")
    {'a': 1.0, 'b': 2.0}
    """
    plain, tagged = {}, {}
    for k, v in values.items():
        scope = only.get(k)
        if "@" in k:
            if config is not None and scope and config in scope:
                tagged[param_path(k)] = v
        elif config is None or not scope_plain or scope is None or config in scope:
            plain[k] = v
    return {**plain, **tagged}
