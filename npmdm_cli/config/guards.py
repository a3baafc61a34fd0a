"""Guards run around PyYAML: a document is checked before and after composing.

Before: control characters anywhere (:func:`check_text`) and flow nesting deeper than
the limit (PyYAML's scanner is quadratic in it). After composing, before constructing:
the size and depth of the node graph with every alias and merge expanded
(:func:`check_expansion`), computed in time linear in the document. Limits are in
:mod:`npmdm_cli.config.limits`.
"""

from __future__ import annotations

import re

from yaml.nodes import MappingNode, Node, SequenceNode

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError, problem

__all__ = ["check_expansion", "check_text"]


def _children(node: Node) -> list[Node]:
    if isinstance(node, MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, SequenceNode):
        return list(node.value)
    return []


def _expanded_size(root: Node) -> int:
    """Nodes of ``root`` with every alias expanded; raises ``_Cycle`` for a self-containing node.

    Each node is sized once (memoised with its height), so the count costs time linear
    in the document even when it stands for 10^9 nodes; the count stops past the limit.
    Nesting through aliases deeper than the limit raises ``_TooDeep``.
    """
    memo: dict[int, tuple[int, int]] = {}  # id -> (expanded size, height)
    active: set[int] = set()
    cap = limits.MAX_EXPANDED_NODES + 1

    def visit(node: Node, depth: int) -> tuple[int, int]:
        key = id(node)
        if key in active:
            raise _Cycle(node)
        if key not in memo:
            active.add(key)
            total, height = 1, 1
            for child in _children(node):
                size, tall = visit(child, depth + 1)
                total, height = min(cap, total + size), max(height, tall + 1)
            active.discard(key)
            memo[key] = (total, height)
        if depth + memo[key][1] - 1 > limits.MAX_DEPTH:
            raise _TooDeep(node)
        return memo[key]

    return visit(root, 1)[0]


class _Cycle(Exception):
    def __init__(self, node: Node):
        self.node = node


class _TooDeep(_Cycle):
    pass


def check_text(text: str, source: str) -> None:
    """Refuse control characters anywhere (comments too) and too deep flow nesting."""
    found = limits.control_character(text)
    if found is not None:
        line, column, code = found
        message = f"control character {code} at column {column} (remove it)"
        raise ConfigError([problem(source, line, None, message)])
    deep = _flow_depth_exceeded(text)
    if deep is not None:
        message = f"nested deeper than {limits.MAX_DEPTH} levels"
        raise ConfigError([problem(source, deep, None, message)])


_FLOW_TOKENS = re.compile(r"""[\[\]{}'"#\n\\]""")


def _flow_depth_exceeded(text: str) -> int | None:
    """The line where ``[``/``{`` nesting passes the depth limit, found without parsing.

    PyYAML's scanner costs time quadratic in the flow nesting depth (10 s for 3000
    levels), so deep flow nesting is refused before parsing. Quoted scalars and comments
    are skipped; an unbalanced bracket in a plain scalar can only make the count high
    by one per bracket. The composer checks the true depth anyway.
    """
    depth, quote, escaped, comment, line = 0, "", False, False, 1
    for match in _FLOW_TOKENS.finditer(text):
        char = match.group()
        if char == "\n":
            line, comment = line + 1, False
            continue
        if comment:
            continue
        if quote:
            if quote == '"' and char == "\\":
                escaped = not escaped
                continue
            if char == quote and not escaped:
                quote = ""
            escaped = False
            continue
        if char in "'\"":
            quote = char
        elif char == "#":
            comment = match.start() == 0 or text[match.start() - 1] in " \t\n"
        elif char in "[{":
            depth += 1
            if depth > limits.MAX_DEPTH:
                return line
        elif char in "]}":
            depth = max(0, depth - 1)
    return None


def check_expansion(node: Node, source: str) -> None:
    try:
        total = _expanded_size(node)
    except _TooDeep as deep:
        line = deep.node.start_mark.line + 1
        message = f"nested deeper than {limits.MAX_DEPTH} levels once aliases are expanded"
        raise ConfigError([problem(source, line, None, message)]) from None
    except _Cycle as cycle:
        line = cycle.node.start_mark.line + 1
        message = "an alias refers to a node that contains it"
        raise ConfigError([problem(source, line, None, message)]) from None
    if total > limits.MAX_EXPANDED_NODES:
        message = (
            f"the document expands to more than {limits.MAX_EXPANDED_NODES:,} nodes "
            "through its aliases and merges"
        )
        raise ConfigError([problem(source, None, None, message)])
