"""Strict YAML loading: predictable scalars, key lines, duplicate keys, bounded documents.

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

Hostile documents end in one config error within a second (the limits are in
:mod:`npmdm_cli.config.limits`): a file over ``MAX_DOCUMENT_BYTES``, a control character
anywhere (comments too), nesting deeper than ``MAX_DEPTH``, more than ``MAX_ALIASES``
aliases, an alias that contains itself, more than ``MAX_EXPANDED_NODES`` nodes once
aliases and merges are expanded ("billion laughs"), and integers of more than
``MAX_INT_DIGITS`` digits.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import ComposerError
from yaml.constructor import ConstructorError
from yaml.events import AliasEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError, problem, short_repr
from npmdm_cli.config.guards import check_expansion, check_text

__all__ = ["StrictLoader", "compose_and_construct", "load_yaml"]

_MERGE_TAG = "tag:yaml.org,2002:merge"
_BOOL_TAG = "tag:yaml.org,2002:bool"
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"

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


def _bounded_int(text: str, node: ScalarNode) -> int:
    """``int(text)`` for at most :data:`~npmdm_cli.config.limits.MAX_INT_DIGITS` digits."""
    digits = sum(ch.isdigit() for ch in text)
    if digits > limits.MAX_INT_DIGITS:
        raise ConstructorError(
            None,
            None,
            f"an integer of {digits} digits (at most {limits.MAX_INT_DIGITS})",
            node.start_mark,
        )
    return int(text.replace("_", ""))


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
        self._depth = 0
        self._aliases = 0

    def compose_node(self, parent: Node | None, index: object) -> Node:
        """Compose one node, refusing deep nesting and many aliases (see the limits)."""
        mark = self.peek_event().start_mark
        if self.check_event(AliasEvent):
            self._aliases += 1
            if self._aliases > limits.MAX_ALIASES:
                raise ComposerError(
                    None, None, f"more than {limits.MAX_ALIASES} aliases (*name)", mark
                )
        self._depth += 1
        try:
            if self._depth > limits.MAX_DEPTH:
                raise ComposerError(
                    None, None, f"nested deeper than {limits.MAX_DEPTH} levels", mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    # -- scalar constructors (also used for explicit !!bool / !!int / !!float tags) --

    def construct_strict_bool(self, node: ScalarNode) -> bool:
        """Construct a boolean; only ``true``/``false`` (any case) are accepted."""
        value = self.construct_scalar(node)
        if not _BOOL_RE.match(value):
            raise ConstructorError(
                None,
                None,
                f"{short_repr(value)} is not a boolean (use true or false)",
                node.start_mark,
            )
        return value.lower() == "true"

    def construct_strict_int(self, node: ScalarNode) -> int:
        """Construct a decimal integer (leading zeros do not mean octal)."""
        value = self.construct_scalar(node)
        if not _INT_RE.match(value):
            raise ConstructorError(
                None, None, f"{short_repr(value)} is not a decimal integer", node.start_mark
            )
        return _bounded_int(value, node)

    def construct_strict_float(self, node: ScalarNode) -> float:
        """Construct a float from any decimal or exponent spelling, or ``.inf``/``.nan``."""
        value = self.construct_scalar(node)
        if _INT_RE.match(value):
            return float(_bounded_int(value, node))
        if not _FLOAT_RE.match(value):
            raise ConstructorError(
                None, None, f"{short_repr(value)} is not a number", node.start_mark
            )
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
            message = f"duplicate key {short_repr(key)}: defined at line {first} and again at line {again}"
            self.problems.append((again, problem(self.source, again, path + (key,), message)))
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
        return problem(source, mark.line + 1 if mark is not None else None, None, message)
    if isinstance(exc, yaml.reader.ReaderError):
        return problem(
            source, None, None, f"YAML syntax error: {exc.reason} (byte offset {exc.position})"
        )
    return problem(source, None, None, f"YAML error: {exc}")


def compose_and_construct(text: str, source: str) -> tuple[Node | None, Any, StrictLoader]:
    """Parse ``text`` into one node and construct it within the limits.

    Parameters
    ----------
    text : str
        A YAML document (a file's text or a ``--set`` value).
    source : str
        The name problems start with.

    Returns
    -------
    node : yaml.nodes.Node or None
        The composed root node (``None`` for an empty document).
    data : object
        The constructed document.
    loader : StrictLoader
        The loader, holding the per-mapping records of :class:`_Walker`.

    Raises
    ------
    ConfigError
        A control character, a YAML error, or a limit of
        :mod:`npmdm_cli.config.limits` exceeded.
    """
    check_text(text, source)
    try:
        loader = StrictLoader(text)
    except yaml.YAMLError as exc:  # the reader checks the characters up front
        raise ConfigError([_yaml_error_problem(source, exc)]) from None
    try:
        node = loader.get_single_node()
        if node is not None:
            check_expansion(node, source)
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        raise ConfigError([_yaml_error_problem(source, exc)]) from None
    finally:
        loader.dispose()
    return node, data, loader


def _read(path: str | Path, source: str) -> str:
    """The file's UTF-8 text, at most :data:`~npmdm_cli.config.limits.MAX_DOCUMENT_BYTES`."""
    try:
        with open(path, "rb") as handle:
            raw = handle.read(limits.MAX_DOCUMENT_BYTES + 1)
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise ConfigError([problem(source, None, None, f"cannot read config: {reason}")]) from None
    if len(raw) > limits.MAX_DOCUMENT_BYTES:
        message = f"config larger than {limits.MAX_DOCUMENT_BYTES:,} bytes"
        raise ConfigError([problem(source, None, None, message)])
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        message = f"cannot read config: not UTF-8 text (byte offset {exc.start})"
        raise ConfigError([problem(source, None, None, message)]) from None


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
    text = _read(path, source)
    node, data, loader = compose_and_construct(text, source)
    if node is None or data is None:
        raise ConfigError(
            [problem(source, None, (), "the config is empty; expected a mapping of keys")]
        )
    if not isinstance(node, MappingNode):
        if isinstance(node, SequenceNode):
            got = "a list"
        else:
            got = f"the scalar {short_repr(data)}"
        message = f"expected a mapping of keys at the top level, got {got}"
        raise ConfigError([problem(source, node.start_mark.line + 1, (), message)])

    walker = _Walker(loader, source)
    walker.walk(node, ())
    if walker.problems:
        walker.problems.sort(key=lambda item: item[0])
        raise ConfigError([problem for _, problem in walker.problems])
    return data, walker.lines
