"""The config error and its one-line problems, pydantic's errors among them.

A problem is one line, ``WHERE: KEY.PATH: message``, where ``WHERE`` is ``FILE:LINE``,
``FILE`` or, for a value that came from the command line, ``--set KEY=VALUE``. Values
are shown through :func:`short_repr`, which never builds the full ``repr()`` of a large
or shared structure (a "billion laughs" document expands to 10^9 items). A pydantic error
(:func:`format_validation_error`) loses its union-member and validator tags
(``controllers.0.dfmrac``), is placed at its key's line (or ``--set`` argument), and an
unknown key gets a "did you mean".
"""

from __future__ import annotations

import difflib
import re
import reprlib
import types
import typing
from typing import TYPE_CHECKING, Any

from npmdm_cli.config.limits import REPR_LIMIT

if TYPE_CHECKING:  # pragma: no cover
    import pydantic


ROOT = "<root>"
#: Problems listed at most; the rest are counted in one last line.
MAX_PROBLEMS = 20

_REPR = reprlib.Repr()
_REPR.maxlevel = 3
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 6
_REPR.maxstring = _REPR.maxother = _REPR.maxlong = 4 * REPR_LIMIT  # then clipped


class ConfigError(Exception):
    """A user's configuration problem, never shown with a traceback.

    ``problems`` holds one formatted line per problem (a str is one problem); newlines are
    folded into spaces, and past :data:`MAX_PROBLEMS` the rest are counted in one line.
    """

    def __init__(self, problems: list[str] | str):
        if isinstance(problems, str):
            problems = [problems]
        lines = [" ".join(str(p).splitlines()) for p in problems]
        if len(lines) > MAX_PROBLEMS:
            more = len(lines) - MAX_PROBLEMS + 1
            lines = [*lines[: MAX_PROBLEMS - 1], f"... and {more} more problems"]
        self.problems: list[str] = lines
        super().__init__(self.problems)

    def __str__(self) -> str:
        return "\n".join(self.problems)

    @classmethod
    def at(cls, source: str, line: int | str | None, message: str, path: tuple | None = None):
        """The error of one :func:`problem` line."""
        return cls([problem(source, line, path, message)])


def format_path(path: tuple) -> str:
    """A key path as the dotted key ``--set`` accepts (each part clipped), or ``<root>``."""
    if not path:
        return ROOT
    return ".".join(clip(str(part)) for part in path)


def matches(pattern: tuple, path: tuple) -> bool:
    """Whether key ``path`` matches ``pattern``, where ``"*"`` stands for any one component."""
    return len(pattern) == len(path) and all(
        p in ("*", q) for p, q in zip(pattern, path, strict=True)
    )


def clip(text: str, limit: int = REPR_LIMIT) -> str:
    """``text`` cut to ``limit`` characters, ending in ``...`` when cut."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def short_repr(value: object, limit: int = REPR_LIMIT) -> str:
    """``repr(value)`` in at most ``limit`` characters and bounded time (:mod:`reprlib`)."""
    return clip(_REPR.repr(value), limit)


def where(source: str, line: int | str | None) -> str:
    """``FILE:LINE``, ``FILE``, or ``FILE: --set KEY=VALUE`` for a value set there (a str)."""
    if isinstance(line, str):
        return f"{source}: {line}"
    return f"{source}:{line}" if line is not None else str(source)


def problem(source: str, line: int | str | None, path: tuple | None, message: str) -> str:
    """Format one problem line ``WHERE: [KEY.PATH: ]message`` (see :func:`where`)."""
    if path is None:
        return f"{where(source, line)}: {message}"
    return f"{where(source, line)}: {format_path(path)}: {message}"


_MISSING = object()
_QUOTED = re.compile(r"'((?:[^'\\]|\\.)*)'")


def _display_loc(loc: tuple, etype: str, data: object) -> tuple:
    """The user's key path in pydantic's ``loc``, walking the validated ``data``.

    A component that is not a key or index of the container reached (but the last of a
    ``missing`` error) is a union-member or validator tag, and is dropped.
    """
    out: list = []
    node = data
    for i, part in enumerate(loc):
        if (isinstance(node, dict) and part in node) or (
            isinstance(node, list) and isinstance(part, int) and -len(node) <= part < len(node)
        ):
            out.append(part)
            node = node[part]
        elif i == len(loc) - 1 and etype == "missing" and isinstance(node, dict):
            out.append(part)
    return tuple(out)


def line_for(loc: tuple, lines: dict[tuple, int | str]) -> int | str | None:
    """Line (or ``--set`` argument) of the longest prefix of ``loc`` found in ``lines``."""
    for end in range(len(loc), 0, -1):
        line = lines.get(loc[:end])
        if line is not None:
            return line
    return None


def _lookup_valid_keys(parent: tuple, valid_keys: dict[tuple, list[str]] | None) -> list[str]:
    """Valid keys at ``parent``; ``"*"`` in a ``valid_keys`` path matches any component."""
    found: list[str] = []
    for pattern, keys in (valid_keys or {}).items():
        if matches(pattern, parent):
            found.extend(k for k in keys if k not in found)
    return found


def suggest(word: object, candidates: list[str]) -> str | None:
    """The candidate closest to ``word`` (:func:`difflib.get_close_matches`, cutoff 0.6)."""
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
    parts = match.group(1).split(".")
    while parts:
        if isinstance(node, dict):
            # the longest run of components that is one key: sweep keys are dotted paths
            size = next((n for n in range(len(parts), 0, -1) if ".".join(parts[:n]) in node), 0)
            if not size and (loc or path):
                return None
            if not size:  # a top-level section the config leaves to its default: no value
                where = loc + tuple(path) + tuple(parts)
                key = ".".join(map(str, where))
                return where, f"{match.group(2)} ({key} is not in the config: its default)"
            key = ".".join(parts[:size])
            node, parts = node[key], parts[size:]
            path.append(key)
        elif isinstance(node, list) and parts[0].isdigit() and int(parts[0]) < len(node):
            node = node[int(parts[0])]
            path.append(int(parts.pop(0)))
        else:
            return None
    return loc + tuple(path), f"{match.group(2)} (got {short_repr(node)})"


#: An unknown key's message that names the key meant (see :func:`_humanize`).
_MEANT = re.compile(r"unknown key \(did you mean '([^']+)'\?\)$")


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
    got = f" (got {short_repr(value)})" if value is not _MISSING else ""

    if etype == "extra_forbidden":
        parent = loc[:-1]
        candidates = _lookup_valid_keys(parent, valid_keys)
        candidates += [k for k in missing_keys.get(parent, []) if k not in candidates]
        guess = suggest(loc[-1] if loc else None, candidates)
        if guess is not None and guess == loc[-1]:  # a key of another member of a union
            return loc, "unknown key here (it belongs to another kind)"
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
        guess = suggest(tag, expected)
        if guess is not None:
            message = f"unknown value {tag!r} (did you mean {guess!r}?)"
        return loc + (key,), message
    if etype in {"model_type", "dataclass_type", "model_attributes_type"}:
        return loc, f"expected a mapping of keys{got}"

    message = str(error.get("msg", etype)).removeprefix("Value error, ")
    message = message.removeprefix("Assertion failed, ")
    if etype == "value_error":
        moved = _relocate(loc, message, value)
        if moved is not None:
            return moved
    if etype == "literal_error" and isinstance(value, str):
        guess = suggest(value, _QUOTED.findall(str(ctx.get("expected", ""))))
        if guess is not None and guess != value:
            return loc, f"{message}{got}; did you mean {guess!r}?"
    return loc, f"{message}{got}"


def format_validation_error(
    err: pydantic.ValidationError,
    source: str,
    lines: dict[tuple, int | str],
    valid_keys: dict[tuple, list[str]] | None = None,
    *,
    data: object,
) -> list[str]:
    """One ``SOURCE:LINE: dotted.loc: message`` line per distinct error, by line number.

    Parameters
    ----------
    err : pydantic.ValidationError
        The error of ``Model.model_validate(data)``.
    source : str
        The name each line starts with (usually the file path).
    lines : dict of tuple to int or str
        Key-path lines of :func:`~npmdm_cli.config.yaml.load_yaml`, or the ``--set`` text
        of a key set there; an error is placed at the longest prefix of its path found.
    valid_keys : dict of tuple to list of str, optional
        Valid keys per parent path (``"*"``: any index or key; see
        :func:`valid_keys_from_model`), the candidates of "did you mean".
    data : object
        The validated input, walked to drop pydantic's union and validator tags from the
        paths.
    """
    errors = err.errors(include_url=False)
    located = [(error, _display_loc(tuple(error["loc"]), error["type"], data)) for error in errors]
    missing_keys: dict[tuple, list[str]] = {}
    for error, loc in located:
        if error["type"] == "missing" and loc and isinstance(loc[-1], str):
            missing_keys.setdefault(loc[:-1], []).append(loc[-1])

    humanized = [_humanize(error, loc, valid_keys, missing_keys) for error, loc in located]
    # a missing key that an unknown key's "did you mean" names is the same mistake: one line
    meant = {
        loc[:-1] + (m.group(1),)
        for loc, message in humanized
        if (m := _MEANT.match(message)) and loc
    }
    found: dict[str, tuple[int, float]] = {}  # each distinct line, in order of the errors
    for (error, _), (loc, message) in zip(located, humanized, strict=True):
        if error["type"] == "missing" and loc in meant:
            continue
        line = line_for(loc, lines)
        found.setdefault(problem(source, line, loc, message), _order(line))
    return sorted(found, key=found.__getitem__)


def valid_keys_from_model(model: type) -> dict[tuple, list[str]]:
    """The field names of a pydantic model and its nested models, per parent path.

    ``"*"`` stands for any list index or mapping key, and a union's members are merged: the
    ``valid_keys`` of :func:`format_validation_error`, e.g. ``{(): ['controllers'],
    ('controllers', '*'): ['name', 'gains'], ('controllers', '*', 'gains'): ['kp']}``.
    """
    import pydantic

    result: dict[tuple, list[str]] = {}

    def visit(annotation: Any, path: tuple, active: frozenset) -> None:
        origin = typing.get_origin(annotation)
        args = typing.get_args(annotation)
        if origin is typing.Annotated:
            visit(args[0], path, active)
        elif origin is typing.Union or origin is types.UnionType:
            for arg in args:
                visit(arg, path, active)
        elif origin is dict:
            visit(args[1], path + ("*",), active)
        elif origin in (list, tuple):
            for arg in args:
                visit(arg, path + ("*",), active)
        elif isinstance(annotation, type) and issubclass(annotation, pydantic.BaseModel):
            if annotation in active:
                return
            keys = result.setdefault(path, [])
            for name, info in annotation.model_fields.items():
                if name not in keys:
                    keys.append(name)
                visit(info.annotation, path + (name,), active | {annotation})

    visit(model, (), frozenset())
    return result


def _order(line: int | str | None) -> tuple[int, float]:
    """File lines first (by number), then ``--set`` arguments, then unlocated problems."""
    if isinstance(line, int):
        return (0, line)
    return (1, 0.0) if isinstance(line, str) else (2, 0.0)
