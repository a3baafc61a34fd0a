"""Tables on the terminal and in a pipe: the one table printer of ``presets`` and ``models``.

On a terminal a table is a rich table as wide as the terminal (or ``COLUMNS``), cells
wrapped at word boundaries. Piped (``npmdm presets | cat``) it is plain text: no box, no
colour, no trailing spaces; one line per row unless ``COLUMNS`` is set, in which case the
cells wrap to fit that width as on a terminal.
"""

from __future__ import annotations

import io
import os
import sys
import textwrap
from collections.abc import Sequence

import typer

#: Width of piped output when ``COLUMNS`` is unset: wide enough that no row wraps.
UNLIMITED = 100_000


def output_width(is_terminal: bool, terminal_width: int) -> int | None:
    """The width a table is fitted to: ``COLUMNS`` if set, else the terminal's; None
    (no limit) when piped without ``COLUMNS``."""
    columns = os.environ.get("COLUMNS", "")
    if columns.isdigit() and int(columns) > 0:
        return int(columns)
    return terminal_width if is_terminal else None


def table_text(
    title: str | None,
    header: Sequence[str],
    rows: Sequence[Sequence[str]],
    *,
    width: int | None,
    boxed: bool = False,
    whole: int = 1,
) -> str:
    """The table as text ``width`` columns wide at most (None: as wide as its rows).

    Parameters
    ----------
    title : str or None
        A line above the table.
    header, rows : sequences of str
        Column names and the cells, row by row.
    width : int or None
        Fit to this many columns, wrapping cells at spaces; None for one line per row.
    boxed : bool
        A rule under the header (the terminal's look); plain columns otherwise.
    whole : int
        The first ``whole`` columns (names) are never wrapped.

    Returns
    -------
    str
        Lines without trailing spaces, ending in a newline.
    """
    from rich import box
    from rich.console import Console
    from rich.table import Table

    table = Table(
        box=box.SIMPLE_HEAD if boxed else None,
        show_edge=False,
        pad_edge=False,
        header_style="bold" if boxed else "",
    )
    for index, name in enumerate(header):
        keep = width is None or index < whole
        table.add_column(name, overflow="fold", no_wrap=keep)
    for row in rows:
        table.add_row(*row)
    buffer = io.StringIO()
    console = Console(
        file=buffer,
        width=width or UNLIMITED,
        highlight=False,
        color_system=None,
        force_terminal=False,
        soft_wrap=False,
        markup=False,  # a name like '[x1, x2]' or 'w=[b]' is text, not rich markup
    )
    if title:
        console.print(title, soft_wrap=True, markup=False)
    console.print(table)
    lines = [line.rstrip() for line in buffer.getvalue().splitlines()]
    return "\n".join(lines).rstrip("\n") + "\n"


def print_table(
    title: str | None, header: Sequence[str], rows: Sequence[Sequence[str]], whole: int = 1
) -> None:
    """Print a table on stdout: boxed and fitted on a terminal, plain when piped
    (``whole`` as in :func:`table_text`)."""
    from rich.console import Console

    console = Console()
    width = output_width(console.is_terminal, console.width)
    text = table_text(title, header, rows, width=width, boxed=console.is_terminal, whole=whole)
    typer.echo(text, nl=False)


def wrapped(text: str, indent: str = "  ") -> str:
    """``text`` wrapped at spaces to the output width (continuation lines indented); as
    it is when piped without ``COLUMNS``."""
    from rich.console import Console

    console = Console()
    width = output_width(console.is_terminal or sys.stdout.isatty(), console.width)
    if width is None:
        return text
    return textwrap.fill(text, width, subsequent_indent=indent, break_on_hyphens=False)
