"""The config error type and the pieces every config message is made of.

A problem is one line, ``WHERE: KEY.PATH: message``, where ``WHERE`` is ``FILE:LINE``,
``FILE`` or, for a value that came from the command line, ``--set KEY=VALUE``. Values
are shown through :func:`short_repr`, which never builds the full ``repr()`` of a large
or shared structure (a "billion laughs" document expands to 10^9 items).
"""

from __future__ import annotations

import reprlib

from npmdm_cli.config.limits import REPR_LIMIT

__all__ = [
    "ROOT",
    "ConfigError",
    "clip",
    "format_path",
    "matches",
    "problem",
    "short_repr",
    "where",
]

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
    """A key path as the dotted key ``--set`` accepts (each part clipped), or ``<root>``.

    Examples
    --------
    >>> format_path(("controllers", 0, "gains"))
    'controllers.0.gains'
    >>> format_path(())
    '<root>'
    """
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
    """``repr(value)`` in at most ``limit`` characters and bounded time (:mod:`reprlib`).

    Examples
    --------
    >>> short_repr([1.5, "a"])
    "[1.5, 'a']"
    >>> short_repr(list(range(10**6)))
    '[0, 1, 2, 3, 4, 5, ...]'
    """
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
