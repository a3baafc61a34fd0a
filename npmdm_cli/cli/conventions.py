"""click/typer habits the ``npmdm`` command keeps: global flags anywhere, -h, readable help.

:class:`NpmdmGroup` is the click group of ``npmdm`` and of its sub-groups (``identify``):

* ``-q``, ``-v`` and ``--debug`` may follow the subcommand (``npmdm run X.yaml -q``): the
  root group moves them in front of it before parsing, except after ``--`` or where they
  are the value of an option (``--label -v``);
* the command list shows each command's whole first paragraph, wrapped at word boundaries
  (click cuts it at 45 characters or at the first ``". "``, e.g. ``(Eq.``);
* metavars read as words (``CONFIG...``, ``--jobs N``, ``--set KEY=VALUE``) instead of the
  type names typer prints (``{config}``, ``<list[str]>``), and repeatable options say so.

``-h`` is the ``help_option_names`` of :data:`CONTEXT_SETTINGS`, which sub-contexts inherit.
"""

from __future__ import annotations

import textwrap
import types
import typing

from typer._click.core import Context
from typer._click.formatting import HelpFormatter
from typer.core import TyperArgument, TyperGroup, TyperOption

#: Context settings of the root app: ``-h`` as ``--help`` everywhere.
CONTEXT_SETTINGS = {"help_option_names": ["-h", "--help"]}

#: The root flags that may also follow the subcommand.
GLOBAL_FLAGS = frozenset({"-q", "--quiet", "-v", "--verbose", "--debug"})

REPEATABLE = "(repeatable)"


class NpmdmFormatter(HelpFormatter):
    """Help wrapped at spaces only: never inside a word, nor at its hyphen (``hold-out``)."""

    def write_dl(self, rows, col_max: int = 30, col_spacing: int = 2) -> None:
        rows = list(rows)
        first_col = min(max((len(a) for a, _ in rows), default=0), col_max) + col_spacing
        text_width = max(self.width - first_col - 2, 10)
        wrap = textwrap.TextWrapper(text_width, break_on_hyphens=False, break_long_words=False).wrap
        indent = " " * self.current_indent
        for first, second in rows:
            self.write(f"{indent}{first}")
            if not second:
                self.write("\n")
                continue
            if len(first) <= first_col - col_spacing:
                self.write(" " * (first_col - len(first)))
            else:
                self.write("\n" + " " * (first_col + self.current_indent))
            lines = [line for para in second.split("\n\n") for line in wrap(para)] or [""]
            self.write(lines[0] + "\n")
            for line in lines[1:]:
                self.write(" " * (first_col + self.current_indent) + line + "\n")


class NpmdmContext(Context):
    """The context of every ``npmdm`` command: help through :class:`NpmdmFormatter`."""

    formatter_class = NpmdmFormatter


def hoist_global_flags(args: list[str], value_options: set[str]) -> list[str]:
    """Move :data:`GLOBAL_FLAGS` that follow the subcommand in front of it.

    Parameters
    ----------
    args : list of str
        The command line after the program name.
    value_options : set of str
        Option names that take a value: a flag right after one of them is its value.

    Returns
    -------
    list of str
        ``args`` with those flags just before the subcommand; nothing after ``--`` moves.
    """
    hoisted: list[str] = []
    rest: list[str] = []
    command_at: int | None = None
    takes_value = False
    for index, token in enumerate(args):
        if token == "--":
            rest.extend(args[index:])
            break
        if command_at is not None and not takes_value and token in GLOBAL_FLAGS:
            hoisted.append(token)
            continue
        if command_at is None and not token.startswith("-"):
            command_at = len(rest)
        takes_value = not takes_value and token in value_options
        rest.append(token)
    if command_at is None:
        return rest
    return rest[:command_at] + hoisted + rest[command_at:]


def _first_paragraph(text: str) -> str:
    return " ".join(text.split("\n\n")[0].split())


#: Metavars by parameter name; others by type (``N`` an integer, ``X`` a number) or name.
METAVARS = {
    "configs": "CONFIG",
    "sets": "KEY=VALUE",
    "maps": "CANONICAL=COLUMN",
    "jobs": "N",
    "out": "PATH",
    "results": "DIR",
    "model": "NAME",
    "preset": "NAME",
    "scheduler": "ADDRESS",
    "only": "TABLES",
    "parameters": "SET",
    "controller_overlay": "FILE",
    "benchmarks": "DIR",
}


def _annotation_kinds(param) -> set:
    """The Python types a parameter's annotation names (``float | None``: float, None)."""
    annotation = getattr(getattr(param, "type_descriptor", None), "annotation", None)
    args = typing.get_args(annotation) if typing.get_origin(annotation) is not None else ()
    return set(args) if args else {annotation}


def _words(param) -> str:
    if param.name in METAVARS:
        return METAVARS[param.name]
    kinds = _annotation_kinds(param)
    kind = getattr(getattr(param, "type", None), "name", "")
    if int in kinds or kind.startswith("integer"):
        return "N"
    if float in kinds or kind.startswith("float"):
        return "X"
    return (param.name or "value").upper()


def _argument_usage(self) -> str:
    name = self.metavar or _words(self)
    if self.nargs != 1:
        name += "..."
    return name if self.required else f"[{name}]"


def _tidy(command) -> None:
    """Readable metavars and "(repeatable)" on a command's parameters (idempotent)."""
    if getattr(command, "_npmdm_tidy", False):
        return
    for param in command.params:
        if isinstance(param, TyperArgument):
            param.metavar = param.metavar or _words(param)
            param.display_type_rich = types.MethodType(lambda self, ctx: None, param)
            param._usage_display_name = types.MethodType(_argument_usage, param)
        elif isinstance(param, TyperOption) and not (param.is_flag or param.count):
            param.metavar = param.metavar or _words(param)
            if param.multiple and REPEATABLE not in (param.help or ""):
                param.help = f"{param.help} {REPEATABLE}" if param.help else REPEATABLE
    command.context_class = NpmdmContext
    command._npmdm_tidy = True


def value_options(group, ctx) -> set[str]:
    """Every option name of ``group``'s tree that takes a value."""
    names: set[str] = set()
    stack = [group]
    while stack:
        command = stack.pop()
        for param in command.params:
            if isinstance(param, TyperOption) and not (param.is_flag or param.count):
                names.update(param.opts)
                names.update(param.secondary_opts)
        if isinstance(command, TyperGroup):
            stack.extend(command.get_command(ctx, n) for n in command.list_commands(ctx))
    return names


class NpmdmGroup(TyperGroup):
    """The ``npmdm`` group: global flags anywhere, whole command summaries, readable metavars."""

    context_class = NpmdmContext

    def get_command(self, ctx, cmd_name):
        command = super().get_command(ctx, cmd_name)
        if command is not None:
            _tidy(command)
        return command

    def parse_args(self, ctx, args):
        # walking the commands' options costs ~15 ms: only when a global flag may need moving
        if ctx.parent is None and GLOBAL_FLAGS.intersection(args[1:]):
            args = hoist_global_flags(list(args), value_options(self, ctx))
        return super().parse_args(ctx, args)

    def format_commands(self, ctx, formatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            command = self.get_command(ctx, name)
            if command is None or command.hidden:
                continue
            text = command.short_help or _first_paragraph(command.help or "")
            rows.append((name, text))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)
