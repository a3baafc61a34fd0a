"""Strict YAML loading, ``--set`` overrides and human-readable config errors.

PyYAML's defaults implement YAML 1.1, whose implicit typing is full of traps for a
configuration file: ``1e-9`` is read as a *string*, ``no``/``off``/``y`` are read as
booleans, ``1:20`` is a base-60 integer, ``2024-01-01`` is a date and duplicate keys
are silently merged (the last one wins). This module provides a loader with a small,
predictable set of scalar rules (close to the YAML 1.2 core schema) that records the
line number of every key, reports duplicate keys as errors, and formats pydantic
validation errors as ``FILE:LINE: dotted.key: message`` lines.

Scalar resolution rules (plain, i.e. unquoted, scalars only; quoted scalars are
always strings):

==============================================  ==========================================
Spelling                                        Result
==============================================  ==========================================
``true``, ``False``, ``TRUE`` (any case)        :class:`bool`
``yes``, ``no``, ``on``, ``off``, ``y``, ``n``  :class:`str` (never booleans, any case)
``null``, ``Null``, ``NULL``, ``~``, empty      ``None``
``42``, ``-7``, ``+3``, ``1_000``               :class:`int`
``010``, ``007``                                :class:`int`, **decimal** (10, 7): no octal
``0x1F``, ``0o17``, ``0b101``                   :class:`str` (no hex/octal/binary ints)
``1.5``, ``1.``, ``.5``, ``1e-9``, ``1E-9``,    :class:`float`
``5e-4``, ``-2.5E+3``, ``1e3``, ``1_000.5``
``.inf``, ``-.inf``, ``.nan`` (YAML spelling)   :class:`float`
``inf``, ``nan``, ``Infinity``                  :class:`str`
``1:20``, ``2024-01-01``, ``12:30:00``          :class:`str` (no sexagesimal, no dates)
``=``                                           :class:`str`
==============================================  ==========================================

Merge keys (``<<: *anchor``) are supported; a key given explicitly next to a merge
overrides the merged one without being a duplicate.
"""

import collections.abc
import difflib
import re
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml
from yaml.constructor import ConstructorError
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

if TYPE_CHECKING:  # pragma: no cover
    import pydantic

__all__ = [
    "ConfigError",
    "StrictLoader",
    "apply_override",
    "format_path",
    "format_validation_error",
    "load_yaml",
    "parse_scalar",
    "parse_set_option",
    "valid_keys_from_model",
]

ROOT = "<root>"
_MERGE_TAG = "tag:yaml.org,2002:merge"
_BOOL_TAG = "tag:yaml.org,2002:bool"
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_REPR_LIMIT = 60
#: Mappings whose keys are dotted paths: ``--set sweep.product.a.b=[..]`` sets key ``a.b``.
_DOTTED_KEY_MAPPINGS = {("sweep", "product"), ("sweep", "zip")}


class ConfigError(Exception):
    """A user's configuration problem: never shown with a traceback.

    Parameters
    ----------
    problems : list of str or str
        One already formatted line per problem (typically
        ``"FILE:LINE: KEY.PATH: message"``). A single string is accepted as a
        one-problem list. Embedded newlines are folded into spaces so that every
        problem stays on one line.

    Attributes
    ----------
    problems : list of str
        The formatted problem lines.

    Examples
    --------
    >>> err = ConfigError(["a.yaml:3: x: unknown key", "a.yaml: y: required key missing"])
    >>> print(err)
    a.yaml:3: x: unknown key
    a.yaml: y: required key missing
    """

    def __init__(self, problems: list[str] | str):
        if isinstance(problems, str):
            problems = [problems]
        self.problems: list[str] = [" ".join(str(p).splitlines()) for p in problems]
        super().__init__(self.problems)

    def __str__(self) -> str:
        return "\n".join(self.problems)


# --------------------------------------------------------------------------------------
# Key paths
# --------------------------------------------------------------------------------------


def format_path(path: tuple) -> str:
    """Format a key path tuple as a dotted key.

    Parameters
    ----------
    path : tuple
        Mapping keys and list indices, outermost first.

    Returns
    -------
    str
        The components joined with ``"."`` (list indices as plain numbers, the same
        spelling ``--set`` accepts), or ``"<root>"`` for the empty path.

    Examples
    --------
    >>> format_path(("controllers", 0, "gains"))
    'controllers.0.gains'
    >>> format_path(())
    '<root>'
    """
    if not path:
        return ROOT
    return ".".join(str(part) for part in path)


def _problem(source: str, line: int | None, path: tuple | None, message: str) -> str:
    """Format one problem line ``SOURCE[:LINE]: [KEY.PATH: ]message``."""
    where = f"{source}:{line}" if line is not None else str(source)
    if path is None:
        return f"{where}: {message}"
    return f"{where}: {format_path(path)}: {message}"


def _short_repr(value: object, limit: int = _REPR_LIMIT) -> str:
    """Return ``repr(value)`` truncated to ``limit`` characters (with ``...``)."""
    text = repr(value)
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return text


# --------------------------------------------------------------------------------------
# The loader
# --------------------------------------------------------------------------------------

_DIGITS = r"[0-9]+(?:_[0-9]+)*"
_EXPONENT = r"[eE][-+]?[0-9]+"
_BOOL_RE = re.compile(r"^(?:[Tt][Rr][Uu][Ee]|[Ff][Aa][Ll][Ss][Ee])$")
_INT_RE = re.compile(rf"^[-+]?{_DIGITS}$")
_FLOAT_RE = re.compile(
    rf"""^(?:
        [-+]?(?:{_DIGITS}\.(?:{_DIGITS})?|\.{_DIGITS})(?:{_EXPONENT})?   # 1.5  1.  .5  1.5e3
      | [-+]?{_DIGITS}{_EXPONENT}                                       # 1e-9  5E+3
      | [-+]?\.(?:inf|Inf|INF)                                          # .inf  -.Inf
      | \.(?:nan|NaN|NAN)                                               # .nan
    )$""",
    re.VERBOSE,
)


@dataclass
class _MappingRecord:
    """What :class:`StrictLoader` learned about one mapping node."""

    merges: list[Node] = field(default_factory=list)
    duplicates: list[tuple[Any, int, int]] = field(default_factory=list)
    entries: dict[Any, tuple[int, Node]] | None = None


class StrictLoader(yaml.SafeLoader):
    """A :class:`yaml.SafeLoader` with unsurprising scalars and duplicate-key detection.

    The implicit resolver table is a copy of SafeLoader's with the YAML 1.1 ``bool``,
    ``int``, ``float``, ``timestamp`` and ``value`` resolvers removed and strict
    ``bool``/``int``/``float`` resolvers added (see the module docstring for the
    rules). :meth:`construct_mapping` records, for every mapping node, the line of each
    key and any duplicate key; :func:`load_yaml` turns these records into key paths.

    Parameters
    ----------
    stream : str or file-like
        The YAML text.
    """

    yaml_implicit_resolvers = {
        first: [
            (tag, regexp)
            for tag, regexp in resolvers
            if tag.rsplit(":", 1)[-1] not in {"bool", "int", "float", "timestamp", "value"}
        ]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }

    def __init__(self, stream):
        super().__init__(stream)
        self._records: dict[int, _MappingRecord] = {}

    # -- scalar constructors (also used for explicit !!bool / !!int / !!float tags) --

    def construct_strict_bool(self, node: ScalarNode) -> bool:
        """Construct a boolean; only ``true``/``false`` (any case) are accepted."""
        value = self.construct_scalar(node)
        if not _BOOL_RE.match(value):
            raise ConstructorError(
                None, None, f"{value!r} is not a boolean (use true or false)", node.start_mark
            )
        return value.lower() == "true"

    def construct_strict_int(self, node: ScalarNode) -> int:
        """Construct a decimal integer (leading zeros do not mean octal)."""
        value = self.construct_scalar(node)
        if not _INT_RE.match(value):
            raise ConstructorError(
                None, None, f"{value!r} is not a decimal integer", node.start_mark
            )
        return int(value.replace("_", ""))

    def construct_strict_float(self, node: ScalarNode) -> float:
        """Construct a float from any decimal or exponent spelling, or ``.inf``/``.nan``."""
        value = self.construct_scalar(node)
        if _INT_RE.match(value):
            return float(int(value.replace("_", "")))
        if not _FLOAT_RE.match(value):
            raise ConstructorError(None, None, f"{value!r} is not a number", node.start_mark)
        text = value.replace("_", "").lower()
        if text.endswith(".inf"):
            return float("-inf") if text.startswith("-") else float("inf")
        if text == ".nan":
            return float("nan")
        return float(text)

    # -- mappings --

    def _register(self, node: MappingNode) -> _MappingRecord:
        """Snapshot a mapping's explicit keys (before merging) and find duplicates."""
        record = self._records.get(id(node))
        if record is not None:
            return record
        record = _MappingRecord()
        seen: dict[Any, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE_TAG:
                record.merges.append(value_node)
                continue
            key = self._construct_key(node, key_node)
            line = key_node.start_mark.line + 1
            if key in seen:
                record.duplicates.append((key, seen[key], line))
            else:
                seen[key] = line
        self._records[id(node)] = record
        return record

    def _construct_key(self, node: MappingNode, key_node: Node) -> Any:
        key = self.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError as exc:
            raise ConstructorError(
                "while constructing a mapping",
                node.start_mark,
                f"found unhashable key ({exc})",
                key_node.start_mark,
            ) from None
        return key

    def flatten_mapping(self, node: MappingNode) -> None:
        """Resolve ``<<`` merge keys, after recording the mapping's explicit keys."""
        self._register(node)
        super().flatten_mapping(node)

    def construct_mapping(self, node: Node, deep: bool = False) -> dict:
        """Construct a mapping, recording key lines and duplicate keys.

        Duplicates among the keys written explicitly in this mapping are recorded (and
        later reported by :func:`load_yaml`); keys brought in by a ``<<`` merge may be
        overridden by explicit keys without being duplicates.

        Parameters
        ----------
        node : yaml.nodes.MappingNode
            The node to construct.
        deep : bool, optional
            Construct nested values immediately.

        Returns
        -------
        dict
            The constructed mapping.
        """
        if not isinstance(node, MappingNode):
            raise ConstructorError(
                None, None, f"expected a mapping node, but found {node.id}", node.start_mark
            )
        self.flatten_mapping(node)
        record = self._records[id(node)]
        mapping: dict = {}
        entries: dict[Any, tuple[int, Node]] = {}
        for key_node, value_node in node.value:
            key = self._construct_key(node, key_node)
            mapping[key] = self.construct_object(value_node, deep=deep)
            entries[key] = (key_node.start_mark.line + 1, value_node)
        record.entries = entries
        return mapping


StrictLoader.add_implicit_resolver(_BOOL_TAG, _BOOL_RE, list("tTfF"))
StrictLoader.add_implicit_resolver(_INT_TAG, _INT_RE, list("-+0123456789"))
StrictLoader.add_implicit_resolver(_FLOAT_TAG, _FLOAT_RE, list("-+.0123456789"))
StrictLoader.add_constructor(_BOOL_TAG, StrictLoader.construct_strict_bool)
StrictLoader.add_constructor(_INT_TAG, StrictLoader.construct_strict_int)
StrictLoader.add_constructor(_FLOAT_TAG, StrictLoader.construct_strict_float)


class _Walker:
    """Turn a loader's per-node records into key-path line numbers and problems."""

    def __init__(self, loader: StrictLoader, source: str):
        self.records = loader._records
        self.source = source
        self.lines: dict[tuple, int] = {}
        self.problems: list[tuple[int, str]] = []
        self._visited: set[int] = set()
        self._dups_reported: set[int] = set()

    def report_duplicates(self, node: Node, path: tuple) -> None:
        if isinstance(node, SequenceNode):  # ``<<: [*a, *b]``
            for item in node.value:
                self.report_duplicates(item, path)
            return
        if not isinstance(node, MappingNode) or id(node) in self._dups_reported:
            return
        self._dups_reported.add(id(node))
        record = self.records.get(id(node))
        if record is None:
            return
        for key, first, again in record.duplicates:
            message = f"duplicate key {key!r}: defined at line {first} and again at line {again}"
            self.problems.append((again, _problem(self.source, again, path + (key,), message)))
        for merged in record.merges:
            self.report_duplicates(merged, path)

    def walk(self, node: Node, path: tuple) -> None:
        if isinstance(node, MappingNode):
            self.report_duplicates(node, path)
        # An aliased node is described once, at its first path: this keeps cycles and
        # "billion laughs" documents cheap. Errors under a later alias still get the
        # line of the aliasing key through the longest-prefix lookup.
        if id(node) in self._visited:
            return
        self._visited.add(id(node))
        if isinstance(node, MappingNode):
            record = self.records.get(id(node))
            for key, (line, value_node) in ((record.entries or {}) if record else {}).items():
                self.lines[path + (key,)] = line
                self.walk(value_node, path + (key,))
        elif isinstance(node, SequenceNode):
            for index, item in enumerate(node.value):
                self.lines[path + (index,)] = item.start_mark.line + 1
                self.walk(item, path + (index,))


def _yaml_error_problem(source: str, exc: yaml.YAMLError) -> str:
    """Format a PyYAML exception as one problem line."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        kind = "invalid value" if isinstance(exc, ConstructorError) else "YAML syntax error"
        message = f"{kind}: "
        if exc.context:
            message += exc.context
            if exc.context_mark is not None and exc.context_mark is not mark:
                message += f" (line {exc.context_mark.line + 1})"
            message += ": " if exc.problem else ""
        message += exc.problem or ""
        if mark is not None:
            message += f" (column {mark.column + 1})"
        return _problem(source, mark.line + 1 if mark is not None else None, None, message)
    if isinstance(exc, yaml.reader.ReaderError):
        return _problem(
            source, None, None, f"YAML syntax error: {exc.reason} (byte offset {exc.position})"
        )
    return _problem(source, None, None, f"YAML error: {exc}")


def _compose_and_construct(text: str, source: str) -> tuple[Node | None, Any, StrictLoader]:
    """Parse ``text`` into one node and construct it; YAML errors become ConfigError."""
    loader = StrictLoader(text)
    try:
        node = loader.get_single_node()
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        raise ConfigError([_yaml_error_problem(source, exc)]) from None
    finally:
        loader.dispose()
    return node, data, loader


def load_yaml(path: str | Path) -> tuple[dict, dict[tuple, int]]:
    """Read a YAML mapping document strictly.

    Parameters
    ----------
    path : str or pathlib.Path
        The configuration file (UTF-8). It is named in messages as given.

    Returns
    -------
    data : dict
        The document, with scalars resolved by the rules in the module docstring.
    lines : dict of tuple to int
        The 1-based line of every key and list item, keyed by its key path, e.g.
        ``("reference", "amplitude_m")`` or
        ``("sweep", "product", "reference.amplitude_m", 0)``. The root itself is not
        included. Content reached a second time through a YAML alias is described only
        at its first location.

    Raises
    ------
    ConfigError
        One line per problem, ``"FILE:LINE: KEY.PATH: message"``: the file cannot be
        read (``"FILE: cannot read config: No such file or directory"``), a YAML syntax
        error (``"FILE:LINE: YAML syntax error: ..."``, no key path), a value that
        contradicts an explicit tag, a document that is empty or not a mapping
        (``"FILE:LINE: <root>: ..."``), and every duplicate key at any depth, naming
        the key and both lines.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.yaml"
    >>> _ = p.write_text("reference:\\n  amplitude_m: 1e-9\\n  enabled: off\\n")
    >>> data, lines = load_yaml(p)
    >>> data
    {'reference': {'amplitude_m': 1e-09, 'enabled': 'off'}}
    >>> lines[("reference", "amplitude_m")]
    2
    """
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise ConfigError([_problem(source, None, None, f"cannot read config: {reason}")]) from None
    except UnicodeDecodeError as exc:
        message = f"cannot read config: not UTF-8 text (byte offset {exc.start})"
        raise ConfigError([_problem(source, None, None, message)]) from None

    node, data, loader = _compose_and_construct(text, source)
    if node is None or data is None:
        raise ConfigError(
            [_problem(source, None, (), "the config is empty; expected a mapping of keys")]
        )
    if not isinstance(node, MappingNode):
        if isinstance(node, SequenceNode):
            got = "a list"
        else:
            got = f"the scalar {_short_repr(data)}"
        message = f"expected a mapping of keys at the top level, got {got}"
        raise ConfigError([_problem(source, node.start_mark.line + 1, (), message)])

    walker = _Walker(loader, source)
    walker.walk(node, ())
    if walker.problems:
        walker.problems.sort(key=lambda item: item[0])
        raise ConfigError([problem for _, problem in walker.problems])
    return data, walker.lines


# --------------------------------------------------------------------------------------
# --set overrides
# --------------------------------------------------------------------------------------


def parse_scalar(text: str) -> object:
    """Parse one ``--set`` value with the same rules as config files.

    Parameters
    ----------
    text : str
        The value as typed, e.g. ``"1e-9"``, ``"[1, 2]"``, ``"{kp: 1}"``, ``"off"``.

    Returns
    -------
    object
        A scalar (``str``, ``int``, ``float``, ``bool`` or ``None``; an empty value is
        ``None``) or a flow-style list/dict. Quote a value to force a string:
        ``'"1e-9"'``.

    Raises
    ------
    ConfigError
        ``"cannot parse value ...: ..."`` when the text is not valid YAML (e.g. an
        unclosed ``[``), is a block collection such as ``a: b`` (which is almost
        always an unquoted string by mistake), or is only a comment (``#3``).

    Examples
    --------
    >>> parse_scalar("1e-9"), parse_scalar("off"), parse_scalar("TRUE"), parse_scalar("[1, 2]")
    (1e-09, 'off', True, [1, 2])
    """
    try:
        node, data, _ = _compose_and_construct(text, "<value>")
    except ConfigError as exc:
        reason = exc.problems[0].split(": ", 1)[-1]
        raise ConfigError([f"cannot parse value {_short_repr(text)}: {reason}"]) from None
    if node is None and text.strip():
        raise ConfigError(
            [
                f"cannot parse value {_short_repr(text)}: it is only a YAML comment; quote it for a string"
            ]
        )
    if isinstance(node, (MappingNode, SequenceNode)) and not node.flow_style:
        raise ConfigError(
            [
                f"cannot parse value {_short_repr(text)}: it reads as a YAML block "
                "collection; quote it for a string or use [..] / {..} flow syntax"
            ]
        )
    return data


def parse_set_option(item: str) -> tuple[str, str]:
    """Split a ``--set KEY=VALUE`` option at the first ``=``.

    Parameters
    ----------
    item : str
        The option argument.

    Returns
    -------
    key : str
        The dotted key, stripped of surrounding whitespace.
    value : str
        The raw value text (everything after the first ``=``, possibly empty).

    Raises
    ------
    ConfigError
        ``"--set ITEM: expected KEY=VALUE"`` when there is no ``=`` or no key.

    Examples
    --------
    >>> parse_set_option("reference.amplitude_m=1e-6")
    ('reference.amplitude_m', '1e-6')
    >>> parse_set_option("label=a=b")
    ('label', 'a=b')
    """
    key, sep, value = item.partition("=")
    if not sep or not key.strip():
        raise ConfigError([f"--set {item}: expected KEY=VALUE"])
    return key.strip(), value


def _describe(value: object) -> str:
    kind = "list" if isinstance(value, list) else type(value).__name__
    article = "an" if kind[0] in "aeiou" else "a"
    return f"{article} {kind} ({_short_repr(value)})"


def apply_override(data: dict, dotted_key: str, raw_value: str) -> None:
    """Apply one ``--set KEY=VALUE`` override in place.

    Parameters
    ----------
    data : dict
        The loaded configuration, modified in place.
    dotted_key : str
        Path such as ``"reference.amplitude_m"`` or ``"controllers.0.gains"``. A
        component indexes a list when the container is a list (``0``, or ``-1`` for
        the last item); otherwise it is a mapping key (an existing integer key is used
        when the file has one, e.g. ``5:``).
    raw_value : str
        The value text, parsed with :func:`parse_scalar`.

    Raises
    ------
    ConfigError
        ``"--set KEY: message"`` for an empty key or path component, a component that
        crosses a scalar, a list index that is not an integer or is out of range, or a
        value that cannot be parsed.

    Notes
    -----
    Missing intermediate mappings are created, and so are intermediate keys whose
    value is ``null`` (``reference:`` left empty in the file).

    Examples
    --------
    >>> cfg = {"reference": {"amplitude_m": 1e-9}, "controllers": [{"gains": [1]}]}
    >>> apply_override(cfg, "reference.amplitude_m", "1e-6")
    >>> apply_override(cfg, "controllers.0.gains", "[2, 3]")
    >>> apply_override(cfg, "sim.dt", "5e-4")
    >>> cfg
    {'reference': {'amplitude_m': 1e-06}, 'controllers': [{'gains': [2, 3]}], 'sim': {'dt': 0.0005}}
    """

    def fail(message: str) -> ConfigError:
        return ConfigError([f"--set {dotted_key}: {message}"])

    if not dotted_key or not dotted_key.strip():
        raise fail("empty key")
    parts = dotted_key.split(".")
    if any(not part for part in parts):
        raise fail("empty path component")
    try:
        value = parse_scalar(raw_value)
    except ConfigError as exc:
        raise fail(exc.problems[0]) from None

    container: Any = data
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = format_path(tuple(parts[:depth]))
        if isinstance(container, list):
            if not re.fullmatch(r"-?[0-9]+", part):
                raise fail(f"{where} is a list; {part!r} is not an index")
            index = int(part)
            if not -len(container) <= index < len(container):
                raise fail(f"index {index} is out of range for {where} (length {len(container)})")
            if last:
                container[index] = value
                return
            if container[index] is None:
                container[index] = {}
            child = container[index]
        elif isinstance(container, dict):
            if tuple(parts[:depth]) in _DOTTED_KEY_MAPPINGS:
                # the keys of these mappings are themselves dotted paths
                container[".".join(parts[depth:])] = value
                return
            key: Any = part
            if key not in container and re.fullmatch(r"-?[0-9]+", part) and int(part) in container:
                key = int(part)
            if last:
                container[key] = value
                return
            if container.get(key) is None:
                container[key] = {}
            child = container[key]
        else:  # pragma: no cover - guarded below before descending
            raise fail(f"{where} is {_describe(container)}")
        if not isinstance(child, (dict, list)):
            here = format_path(tuple(parts[: depth + 1]))
            raise fail(
                f"cannot set {parts[depth + 1]!r} inside {here}, which is {_describe(child)}"
            )
        container = child


# --------------------------------------------------------------------------------------
# pydantic errors
# --------------------------------------------------------------------------------------

_MISSING = object()
_GENERATED_LOC = re.compile(r"[\[\]()]")  # 'list[float]', 'function-after[...]', '[key]'
_QUOTED = re.compile(r"'((?:[^'\\]|\\.)*)'")


def _display_loc(loc: tuple, etype: str, lines: dict[tuple, int], data: object) -> tuple:
    """Drop pydantic's union/validator tags from ``loc``, keeping the user's key path.

    With ``data`` (the validated input) the loc is walked through the actual
    containers: a component that is not a key/index of the current container is a
    pydantic tag, except the final component of a ``missing`` error. Without
    ``data``, components are tags when they look generated (``list[float]``), when
    skipping them makes the next component a key known from ``lines``, or when they
    would be a child of a scalar (``amplitude.float``).
    """
    out: list = []
    node = data
    for i, part in enumerate(loc):
        last = i == len(loc) - 1
        if data is not _MISSING:
            if isinstance(node, dict) and part in node:
                out.append(part)
                node = node[part]
            elif (
                isinstance(node, list) and isinstance(part, int) and -len(node) <= part < len(node)
            ):
                out.append(part)
                node = node[part]
            elif last and etype == "missing" and isinstance(node, dict):
                out.append(part)
            continue
        here = tuple(out)
        if here + (part,) in lines:
            out.append(part)
        elif isinstance(part, str) and _GENERATED_LOC.search(part):
            continue
        elif not last and here + (loc[i + 1],) in lines:
            continue
        elif here in lines and etype != "missing" and not any(_extends(k, here) for k in lines):
            continue  # ``here`` is a scalar in the file: ``part`` can only be a tag
        else:
            out.append(part)
    return tuple(out)


def _extends(path: tuple, prefix: tuple) -> bool:
    return len(path) > len(prefix) and path[: len(prefix)] == prefix


def _line_for(loc: tuple, lines: dict[tuple, int]) -> int | None:
    """Line of the longest prefix of ``loc`` found in ``lines``."""
    for end in range(len(loc), 0, -1):
        line = lines.get(loc[:end])
        if line is not None:
            return line
    return None


def _lookup_valid_keys(parent: tuple, valid_keys: dict[tuple, list[str]] | None) -> list[str]:
    """Valid keys at ``parent``; ``"*"`` in a ``valid_keys`` path matches any component."""
    if not valid_keys:
        return []
    if parent in valid_keys:
        return list(valid_keys[parent])
    found: list[str] = []
    for pattern, keys in valid_keys.items():
        if len(pattern) == len(parent) and all(
            p == "*" or p == q for p, q in zip(pattern, parent, strict=True)
        ):
            found.extend(k for k in keys if k not in found)
    return found


def _suggest(word: object, candidates: list[str]) -> str | None:
    if not isinstance(word, str) or not candidates:
        return None
    match = difflib.get_close_matches(word, candidates, n=1, cutoff=0.6)
    return match[0] if match else None


def _discriminator(ctx: dict) -> str | None:
    quoted = _QUOTED.fullmatch(str(ctx.get("discriminator", "")))
    return quoted.group(1) if quoted else None


_KEY_PREFIX = re.compile(r"^([A-Za-z_][A-Za-z0-9_.]*): (.+)$", re.DOTALL)


def _relocate(loc: tuple, message: str, value: object) -> tuple[tuple, str] | None:
    """Move a model validator's ``"KEY: message"`` error from the model to ``KEY``."""
    match = _KEY_PREFIX.match(message)
    if match is None or not isinstance(value, dict):
        return None
    node: object = value
    path: list = []
    for part in match.group(1).split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
            path.append(part)
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
            path.append(int(part))
        else:
            return None
    return loc + tuple(path), f"{match.group(2)} (got {_short_repr(node)})"


def _humanize(
    error: dict,
    loc: tuple,
    valid_keys: dict[tuple, list[str]] | None,
    missing_keys: dict[tuple, list[str]],
) -> tuple[tuple, str]:
    """Return ``(loc, message)`` for one pydantic error dict."""
    etype = error["type"]
    ctx = error.get("ctx") or {}
    value = error.get("input", _MISSING)
    got = f" (got {_short_repr(value)})" if value is not _MISSING else ""

    if etype == "extra_forbidden":
        parent = loc[:-1]
        candidates = _lookup_valid_keys(parent, valid_keys)
        candidates += [k for k in missing_keys.get(parent, []) if k not in candidates]
        guess = _suggest(loc[-1] if loc else None, candidates)
        if guess is not None:
            return loc, f"unknown key (did you mean {guess!r}?)"
        if candidates:
            shown = ", ".join(sorted(candidates)[:15]) + (", ..." if len(candidates) > 15 else "")
            return loc, f"unknown key (valid keys: {shown})"
        return loc, "unknown key"
    if etype == "missing":
        index = error["loc"][-1] if error["loc"] else None
        if isinstance(index, int) and isinstance(value, (list, tuple)):
            return loc, f"too few values: item {index} is missing{got}"
        return loc, "required key missing"
    if etype == "union_tag_not_found" and (key := _discriminator(ctx)):
        return loc + (key,), "required key missing"
    if etype == "union_tag_invalid" and (key := _discriminator(ctx)):
        tag = ctx.get("tag")
        expected = _QUOTED.findall(str(ctx.get("expected_tags", "")))
        message = f"unknown value {tag!r} (expected one of: {', '.join(map(repr, expected))})"
        guess = _suggest(tag, expected)
        if guess is not None:
            message = f"unknown value {tag!r} (did you mean {guess!r}?)"
        return loc + (key,), message
    if etype in {"model_type", "dataclass_type", "model_attributes_type"}:
        return loc, f"expected a mapping of keys{got}"

    message = str(error.get("msg", etype))
    for noise in ("Value error, ", "Assertion failed, "):
        if message.startswith(noise):
            message = message[len(noise) :]
    if etype == "value_error":
        moved = _relocate(loc, message, value)
        if moved is not None:
            return moved
    if etype == "literal_error" and isinstance(value, str):
        guess = _suggest(value, _QUOTED.findall(str(ctx.get("expected", ""))))
        if guess is not None and guess != value:
            return loc, f"{message}{got}; did you mean {guess!r}?"
    return loc, f"{message}{got}"


def format_validation_error(
    err: "pydantic.ValidationError",
    source: str,
    lines: dict[tuple, int],
    valid_keys: dict[tuple, list[str]] | None = None,
    *,
    data: object = _MISSING,
) -> list[str]:
    """Format a pydantic validation error as one ``SOURCE:LINE: dotted.loc: message`` line per error.

    Parameters
    ----------
    err : pydantic.ValidationError
        The error raised by ``Model.model_validate(data)``.
    source : str
        Name of the configuration (usually the file path) to start each line with.
    lines : dict of tuple to int
        Key-path line numbers from :func:`load_yaml`. The line of an error is that of
        the longest prefix of its location found here; ``":LINE"`` is omitted when no
        prefix is known (e.g. a required top-level key).
    valid_keys : dict of tuple to list of str, optional
        Valid keys per parent key path, used to suggest the closest valid key for an
        unknown one (:func:`difflib.get_close_matches`). ``"*"`` in a path matches any
        list index or mapping key; :func:`valid_keys_from_model` builds this mapping
        from a model. Required keys reported missing in the same mapping are always
        candidates too.
    data : object, optional
        The input that was validated. When given, pydantic's union-member and
        validator tags in locations (``controllers.0.dfmrac.gains``,
        ``amplitude.list[float]``) are removed exactly by walking the data; without
        it, a heuristic based on ``lines`` is used.

    Returns
    -------
    list of str
        One line per distinct error, ordered by line number (errors without a line
        last). Messages are: ``unknown key`` (with a suggestion when possible),
        ``required key missing``, or pydantic's message followed by the offending
        input, ``(got <repr truncated to 60 chars>)``; model names and documentation
        URLs are dropped.

    Examples
    --------
    >>> from pydantic import BaseModel, ConfigDict, ValidationError
    >>> class Ref(BaseModel):
    ...     model_config = ConfigDict(extra="forbid")
    ...     amplitude_m: float
    >>> try:
    ...     Ref.model_validate({"amplitud_m": 1.0})
    ... except ValidationError as exc:
    ...     print("\\n".join(format_validation_error(exc, "c.yaml", {("amplitud_m",): 2})))
    c.yaml:2: amplitud_m: unknown key (did you mean 'amplitude_m'?)
    c.yaml: amplitude_m: required key missing
    """
    errors = err.errors(include_url=False)
    located = [
        (error, _display_loc(tuple(error["loc"]), error["type"], lines, data)) for error in errors
    ]
    missing_keys: dict[tuple, list[str]] = {}
    for error, loc in located:
        if error["type"] == "missing" and loc and isinstance(loc[-1], str):
            missing_keys.setdefault(loc[:-1], []).append(loc[-1])

    result: list[tuple[float, str]] = []
    seen: set[str] = set()
    for error, loc in located:
        loc, message = _humanize(error, loc, valid_keys, missing_keys)
        line = _line_for(loc, lines)
        text = _problem(source, line, loc, message)
        if text not in seen:
            seen.add(text)
            result.append((line if line is not None else float("inf"), text))
    result.sort(key=lambda item: item[0])
    return [text for _, text in result]


def valid_keys_from_model(model: type) -> dict[tuple, list[str]]:
    """Collect the valid keys of a pydantic model and its nested models.

    Parameters
    ----------
    model : type
        A :class:`pydantic.BaseModel` subclass.

    Returns
    -------
    dict of tuple to list of str
        Valid keys (field aliases when set, else names) per parent path, with ``"*"``
        standing for any list index or mapping key; suitable as ``valid_keys`` for
        :func:`format_validation_error`. Members of a union at the same path have
        their keys merged.

    Examples
    --------
    >>> from pydantic import BaseModel
    >>> class Gains(BaseModel):
    ...     kp: float
    >>> class Ctrl(BaseModel):
    ...     name: str
    ...     gains: Gains
    >>> class Cfg(BaseModel):
    ...     controllers: list[Ctrl]
    >>> valid_keys_from_model(Cfg)
    {(): ['controllers'], ('controllers', '*'): ['name', 'gains'], ('controllers', '*', 'gains'): ['kp']}
    """
    import pydantic

    result: dict[tuple, list[str]] = {}
    sequences = (list, tuple, set, frozenset, collections.abc.Sequence, collections.abc.Set)
    mappings = (dict, collections.abc.Mapping)

    def visit(annotation: Any, path: tuple, active: frozenset) -> None:
        origin = typing.get_origin(annotation)
        args = typing.get_args(annotation)
        if origin is typing.Annotated:
            visit(args[0], path, active)
        elif origin is typing.Union or origin is types.UnionType:
            for arg in args:
                visit(arg, path, active)
        elif origin in mappings:
            if len(args) == 2:
                visit(args[1], path + ("*",), active)
        elif origin in sequences:
            for arg in args:
                if arg is not Ellipsis:
                    visit(arg, path + ("*",), active)
        elif isinstance(annotation, type) and issubclass(annotation, pydantic.BaseModel):
            if annotation in active:
                return
            keys = result.setdefault(path, [])
            for name, info in annotation.model_fields.items():
                alias = (
                    info.validation_alias if isinstance(info.validation_alias, str) else info.alias
                )
                key = alias or name
                if key not in keys:
                    keys.append(key)
                visit(info.annotation, path + (key,), active | {annotation})

    visit(model, (), frozenset())
    return result
