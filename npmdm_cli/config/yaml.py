"""Strict YAML: ruamel.yaml's YAML 1.2 parser, a small set of scalar rules, key lines, limits.

ruamel.yaml composes the document into nodes with line marks (nesting bounded by its
``max_depth``); one walk here builds them, recording the line of every key and list item,
reporting every duplicate key and expanding ``<<`` merges. Scalars follow "The YAML rules"
of ``docs/usage.md``; the hostile-input limits are :mod:`npmdm_cli.config.limits`.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.composer import Composer, ComposerError, MaxDepthExceededError
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import AliasEvent
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from ruamel.yaml.reader import ReaderError
from ruamel.yaml.resolver import BaseResolver

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError, problem, short_repr

_TAG = "tag:yaml.org,2002:"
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
_NULL_RE = re.compile(r"^(?:~|null|Null|NULL|)$")
#: What an escape may not produce in a string: C0 controls except TAB and LF, DEL, C1.
_ESCAPED_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")
_DEEP = f"nested deeper than {limits.MAX_DEPTH} levels"


class _Resolver(BaseResolver):
    """Implicit tags of plain scalars by the rules of the module docstring only."""

    yaml_implicit_resolvers: dict = {}
    processing_version = (1, 2)  # the parser's YAML 1.2 syntax rules

    def __init__(self, version: object = None, loader: object = None) -> None:
        super().__init__(loadumper=loader)


for _name, _regexp, _first in (
    ("bool", _BOOL_RE, "tTfF"),
    ("int", _INT_RE, "-+0123456789"),
    ("float", _FLOAT_RE, "-+.0123456789"),
    ("null", _NULL_RE, ["~", "n", "N", ""]),
    ("merge", re.compile(r"^<<$"), "<"),
):
    _Resolver.add_implicit_resolver_base(_TAG + _name, _regexp, list(_first))


class _Composer(Composer):
    """ruamel's composer, counting aliases against the limit and refusing a reused anchor."""

    def __init__(self, loader: Any = None) -> None:
        super().__init__(loader)
        self.warn_double_anchors = False
        self.aliases = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.parser.check_event(AliasEvent):
            self.aliases += 1
            if self.aliases > limits.MAX_ALIASES:
                mark = self.parser.peek_event().start_mark
                raise ComposerError(
                    None, None, f"more than {limits.MAX_ALIASES} aliases (*name)", mark
                )
        else:
            event = self.parser.peek_event()
            if event.anchor is not None and event.anchor in self.anchors:
                first = self.anchors[event.anchor].start_mark
                raise ComposerError(
                    f"found duplicate anchor {event.anchor!r}; first occurrence",
                    first,
                    "second occurrence",
                    event.start_mark,
                )
        return super().compose_node(parent, index)


class _Invalid(Exception):
    """A value the rules refuse, at a node (formatted by :func:`compose_and_construct`)."""

    def __init__(self, node: Node, message: str, path: tuple | None = None):
        self.node, self.message, self.path = node, message, path


def _number(text: str, node: Node) -> int:
    """``int(text)`` for at most :data:`~npmdm_cli.config.limits.MAX_INT_DIGITS` digits."""
    digits = sum(ch.isdigit() for ch in text)
    if digits > limits.MAX_INT_DIGITS:
        raise _Invalid(node, f"an integer of {digits} digits (at most {limits.MAX_INT_DIGITS})")
    return int(text.replace("_", ""))


def _scalar(node: ScalarNode, path: tuple) -> Any:
    """The value of a scalar node by its (resolved or explicit) tag."""
    tag, text = str(node.tag), node.value
    if tag == _TAG + "str":
        found = _ESCAPED_CONTROL.search(text)
        if found is not None:
            code = f"U+{ord(found.group()):04X}"
            raise _Invalid(node, f"control character {code} in a string (remove it)", path)
        return text
    if tag == _TAG + "null":
        if not _NULL_RE.match(text):
            raise _Invalid(node, f"{short_repr(text)} is not null (use null or ~)")
        return None
    if tag == _TAG + "bool":
        if not _BOOL_RE.match(text):
            raise _Invalid(node, f"{short_repr(text)} is not a boolean (use true or false)")
        return text.lower() == "true"
    if tag == _TAG + "int":
        if not _INT_RE.match(text):
            raise _Invalid(node, f"{short_repr(text)} is not a decimal integer")
        return _number(text, node)
    if tag == _TAG + "float":
        if _INT_RE.match(text):
            return float(_number(text, node))
        if not _FLOAT_RE.match(text):
            raise _Invalid(node, f"{short_repr(text)} is not a number")
        text = text.replace("_", "").lower()  # .inf, -.inf, .nan as Python spells them
        return float(text.replace(".inf", "inf").replace(".nan", "nan"))
    raise _Invalid(node, f"could not determine a constructor for the tag {short_repr(tag)}")


_COLLECTION_TAGS = {SequenceNode: _TAG + "seq", MappingNode: _TAG + "map"}


class _Builder:
    """Build Python data from composed nodes: key lines, duplicate keys, expansion limits.

    A node reached again through an alias is the same object, built once at its first path
    with its expanded size and height, so that "billion laughs" stays linear.
    """

    def __init__(self, source: str):
        self.source = source
        self.lines: dict[tuple, int] = {}
        self.problems: list[tuple[int, str]] = []
        self._built: dict[int, tuple[Any, int, int]] = {}  # id -> (value, size, height)
        self._active: set[int] = set()
        self._entries: dict[int, dict[Any, tuple[int, Node]]] = {}

    def build(self, node: Node, path: tuple, depth: int = 1) -> tuple[Any, int, int]:
        """``(value, expanded size, height)`` of ``node`` at ``depth`` (the root is 1)."""
        if id(node) in self._active:
            message = "an alias refers to a node that contains it"
            raise ConfigError.at(self.source, node.start_mark.line + 1, message)
        if id(node) not in self._built:
            self._active.add(id(node))
            acc = [1, 1]
            self._built[id(node)] = (self._construct(node, path, depth, acc), *acc)
            self._active.discard(id(node))
        built = self._built[id(node)]
        if depth + built[2] - 1 > limits.MAX_DEPTH:
            message = f"{_DEEP} once aliases are expanded"
            raise ConfigError.at(self.source, node.start_mark.line + 1, message)
        return built

    def _child(self, node: Node, path: tuple, depth: int, acc: list[int]) -> Any:
        """Build a child of the node at ``depth``, adding its size and height to ``acc``."""
        value, size, height = self.build(node, path, depth + 1)
        acc[0] = min(limits.MAX_EXPANDED_NODES + 1, acc[0] + size)
        acc[1] = max(acc[1], height + 1)
        return value

    def _construct(self, node: Node, path: tuple, depth: int, acc: list[int]) -> Any:
        kind = _COLLECTION_TAGS.get(type(node))
        if kind is not None and str(node.tag) != kind:
            tag = short_repr(str(node.tag))
            raise _Invalid(node, f"could not determine a constructor for the tag {tag}")
        if isinstance(node, ScalarNode):
            return _scalar(node, path)
        if isinstance(node, SequenceNode):
            items = []
            for index, item in enumerate(node.value):
                self.lines[path + (index,)] = item.start_mark.line + 1
                items.append(self._child(item, path + (index,), depth, acc))
            return items
        # Merged entries first and explicit ones after, each overriding in place, as PyYAML
        # orders them; of a list of merged mappings the first wins.
        merged: list[tuple[Any, tuple[int, Node]]] = []
        explicit: list[tuple[Any, tuple[int, Node]]] = []
        seen: dict[Any, int] = {}
        for key_node, value_node in node.value:
            if str(key_node.tag) == _TAG + "merge":
                many = isinstance(value_node, SequenceNode)
                for source in reversed(value_node.value) if many else [value_node]:
                    if not isinstance(source, MappingNode):
                        message = "expected a mapping or a list of mappings for merging"
                        raise _Invalid(source, message)
                    self._child(source, path, depth + many, acc)
                    merged.extend(self._entries[id(source)].items())
                continue
            key = self._key(key_node, path, depth, acc)
            line = key_node.start_mark.line + 1
            if key in seen:
                message = f"duplicate key {short_repr(key)}: defined at line {seen[key]} and again at line {line}"
                self.problems.append((line, problem(self.source, line, path + (key,), message)))
            else:
                seen[key] = line
            explicit.append((key, (line, value_node)))
        entries = self._entries[id(node)] = dict(merged + explicit)
        mapping = {}
        for key, (line, value_node) in entries.items():
            self.lines[path + (key,)] = line
            mapping[key] = self._child(value_node, path + (key,), depth, acc)
        return mapping

    def _key(self, node: Node, path: tuple, depth: int, acc: list[int]) -> Any:
        try:
            key = self._child(node, path, depth, acc)
        except _Invalid as bad:
            bad.message = bad.message.replace(" in a string ", " in a key ")
            raise
        try:
            hash(key)
        except TypeError:
            raise _Invalid(node, f"found unhashable key {short_repr(key)}") from None
        return key


def _yaml_error_problem(source: str, exc: YAMLError) -> str:
    """Format a ruamel.yaml exception as one problem line."""
    if isinstance(exc, MaxDepthExceededError):
        line = exc.problem_mark.line + 1 if exc.problem_mark is not None else None
        return problem(source, line, None, _DEEP)
    if isinstance(exc, MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        message = "YAML syntax error: "
        if exc.context:
            message += exc.context
            if exc.context_mark is not None and exc.context_mark is not mark:
                message += f" (line {exc.context_mark.line + 1})"
            message += ": " if exc.problem else ""
        message += exc.problem or ""
        if mark is not None:
            message += f" (column {mark.column + 1})"
        return problem(source, mark.line + 1 if mark is not None else None, None, message)
    if isinstance(exc, ReaderError):
        message = f"YAML syntax error: {exc.reason} (byte offset {exc.position})"
        return problem(source, None, None, message)
    return problem(source, None, None, f"YAML error: {exc}")


def compose_and_construct(text: str, source: str) -> tuple[Node | None, Any, dict[tuple, int]]:
    """``(root node or None, data, lines)`` of a YAML document, built within the limits.

    ``text`` is a file's text or a ``--set`` value and ``source`` the name problems start
    with; ``lines`` is that of :func:`load_yaml`. Any problem is a :class:`ConfigError`.
    """
    found = limits.control_character(text)
    if found is not None:
        line, column, code = found
        raise ConfigError.at(
            source, line, f"control character {code} at column {column} (remove it)"
        )
    yaml = YAML(typ="safe", pure=True)
    yaml.Resolver, yaml.Composer, yaml.max_depth = _Resolver, _Composer, limits.MAX_DEPTH
    try:
        node = yaml.compose(text)
    except YAMLError as exc:
        raise ConfigError([_yaml_error_problem(source, exc)]) from None
    if node is None:
        return None, None, {}
    builder = _Builder(source)
    try:
        data, size, _ = builder.build(node, ())
    except _Invalid as bad:
        line, column = bad.node.start_mark.line + 1, bad.node.start_mark.column + 1
        if bad.path is not None:  # a string's problem: named by its key, if any
            raise ConfigError.at(source, line, bad.message, bad.path or None) from None
        raise ConfigError.at(
            source, line, f"invalid value: {bad.message} (column {column})"
        ) from None
    if size > limits.MAX_EXPANDED_NODES:
        message = f"the document expands to more than {limits.MAX_EXPANDED_NODES:,} nodes"
        raise ConfigError.at(source, None, message + " through its aliases and merges")
    if builder.problems:
        raise ConfigError([text for _, text in sorted(builder.problems, key=lambda p: p[0])])
    return node, data, builder.lines


def _read(path: str | Path, source: str) -> str:
    """The file's UTF-8 text, at most :data:`~npmdm_cli.config.limits.MAX_DOCUMENT_BYTES`."""
    try:
        with open(path, "rb") as handle:
            raw = handle.read(limits.MAX_DOCUMENT_BYTES + 1)
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise ConfigError.at(source, None, f"cannot read config: {reason}") from None
    if len(raw) > limits.MAX_DOCUMENT_BYTES:
        raise ConfigError.at(
            source, None, f"config larger than {limits.MAX_DOCUMENT_BYTES:,} bytes"
        )
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        message = f"cannot read config: not UTF-8 text (byte offset {exc.start})"
        raise ConfigError.at(source, None, message) from None


def load_yaml(path: str | Path) -> tuple[dict, dict[tuple, int]]:
    """``(data, lines)`` of a YAML mapping file (UTF-8, named in messages as given).

    ``lines`` holds the 1-based line of every key and list item by key path, e.g.
    ``("sweep", "product", "reference.amplitude_m", 0)``; content reached again through an
    alias is described at its first place only, a merged key where its value is written.
    Every problem (unreadable file, YAML syntax, a refused value, an empty or non-mapping
    document, each duplicate key) is a line ``FILE:LINE: KEY.PATH: message`` of one
    :class:`ConfigError`.
    """
    source = str(path)
    node, data, lines = compose_and_construct(_read(path, source), source)
    if node is None or data is None:
        raise ConfigError.at(source, None, "the config is empty; expected a mapping of keys", ())
    if not isinstance(node, MappingNode):
        got = "a list" if isinstance(node, SequenceNode) else f"the scalar {short_repr(data)}"
        message = f"expected a mapping of keys at the top level, got {got}"
        raise ConfigError.at(source, node.start_mark.line + 1, message, ())
    return data, lines
