"""The ``npmdm`` application: its options, verbosity, and the error guard every command wears.

Exit codes: 0 success; 1 some run failed (the others still finish and are written);
2 usage or configuration error, or a file the command cannot read or write (one line per
problem, no traceback unless ``--debug``); 3 an unexpected error (one line, ``--debug`` for
the traceback); 130 / 143 after SIGINT / SIGTERM; 141 when the reader of stdout went away
(``npmdm ... | head -1``: quietly, as unix tools end on SIGPIPE).
"""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import sys
import threading
import traceback
from dataclasses import dataclass
from typing import Annotated

import typer

from npmdm_cli.cli.conventions import CONTEXT_SETTINGS, NpmdmGroup
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.fingerprint import __version__
from npmdm_cli.progress import progress

# Start-up is kept short (`npmdm --help` imports typer and nothing heavy): numpy, scipy,
# pandas, numba and matplotlib are imported inside the commands that need them.

app = typer.Typer(
    cls=NpmdmGroup,
    context_settings=CONTEXT_SETTINGS,
    add_completion=True,
    # plain click help: no rich/markdown-it import (~0.3 s at start-up), no markup to escape
    rich_markup_mode=None,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Simulate and compare adaptive controllers on the NPMDM vertical axis.",
)


@dataclass
class State:
    debug: bool = False
    verbosity: int = 0  # -1 quiet, 0 normal, 1 verbose


def say(text: str, level: int = 0) -> None:
    """Print ``text`` on stdout if the verbosity is at least ``level`` (0: normal)."""
    if STATE.verbosity >= level:
        typer.echo(text)


STATE = State()


class UsageError(Exception):
    """A usage problem reported as one line with exit code 2."""


def _fail(lines: list[str], code: int = 2) -> None:
    """Print ``lines`` on stderr and exit with ``code``.

    With ``--debug``, an error being handled (a user error, exit 1 to 3) first prints its
    traceback: this is the one place that decides, for every command and error type.
    """
    if STATE.debug and code < 128 and sys.exc_info()[1] is not None:
        traceback.print_exc()
    for line in lines:
        typer.echo(line, err=True)
    raise typer.Exit(code)


INTERRUPTED = "npmdm: interrupted; finished runs are kept under runs/ (rerun to resume)"

#: Exit code after a closed stdout pipe: 128 + SIGPIPE, what a unix tool killed by it gives.
BROKEN_PIPE_EXIT = 128 + signal.SIGPIPE


class Terminated(KeyboardInterrupt):
    """SIGTERM outside a sweep: unwinds like Ctrl-C (pools shut, records kept), exit 143."""

    def __init__(self, signum: int = signal.SIGTERM) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _raise_terminated(signum: int, _frame) -> None:
    raise Terminated(signum)


def install_signal_handlers() -> None:
    """SIGTERM raises :class:`Terminated` in the main thread, as SIGINT raises
    KeyboardInterrupt: every ``finally`` and pool shutdown then runs on both signals.

    Sweeps replace both handlers by a flag while they run
    (:func:`npmdm_cli.study.executors.base.deferred_signals`).
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise_terminated)


def signal_number(exc: BaseException | None) -> int:
    """The signal behind ``exc`` or its chain (SIGINT when none says), 0 if none is."""
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return getattr(exc, "signum", signal.SIGINT)
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return 0


def quiet_broken_pipe() -> None:
    """Exit 141 without a word: the reader of stdout is gone (``npmdm ... | head -1``).

    stdout is pointed at /dev/null first, so that the interpreter's final flush of the
    lines still buffered cannot raise a second BrokenPipeError at exit.
    """
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    raise typer.Exit(BROKEN_PIPE_EXIT)


def _os_error_line(exc: OSError) -> str:
    """One line naming the path and the cause of a failed read or write."""
    where = exc.filename if exc.filename is not None else "a file"
    if exc.filename2 is not None:
        where = f"{where} -> {exc.filename2}"
    why = exc.strerror or type(exc).__name__
    return f"npmdm: cannot use {where}: {why}"


def guarded(fn):
    """Turn user errors into one line + exit 2, and unexpected ones into one line + exit 3."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except ConfigError as exc:
            _fail(exc.problems)
        except UsageError as exc:
            _fail([f"npmdm: {exc}"])
        except KeyboardInterrupt as exc:  # SIGINT 130, SIGTERM 143 (executors.Interrupted)
            _fail([INTERRUPTED], 128 + getattr(exc, "signum", 2))
        except BrokenPipeError:
            quiet_broken_pipe()
        except Exception as exc:  # noqa: BLE001
            # imported only on failure: they pull in numpy/pandas, which start-up avoids
            from npmdm_cli.study.executors.base import SchedulerError
            from npmdm_cli.study.records import ENVIRONMENT_ERRNOS, OutputDirError, storage_error

            if isinstance(exc, (OutputDirError, SchedulerError)):  # StorageError: 1 or 2
                _fail([f"npmdm: {exc}"], getattr(exc, "exit_code", 2))
            if isinstance(exc, OSError) and (exc.filename or exc.errno in ENVIRONMENT_ERRNOS):
                _fail([f"npmdm: {storage_error(exc.filename, exc)}"])  # a table, figure, page
            from npmdm_cli.study.rows import interrupted

            if interrupted(exc):  # Ctrl-C inside a numba kernel arrives as SystemError
                _fail([INTERRUPTED], 128 + signal_number(exc))
            if isinstance(exc, OSError):  # read-only, full or missing: the environment's
                _fail([_os_error_line(exc)])
            _fail([f"npmdm: internal error: {type(exc).__name__}: {exc} (rerun with --debug)"], 3)

    return wrapper


def _version(value: bool) -> None:
    if value:
        typer.echo(f"npmdm {__version__}")
        raise typer.Exit()


@app.callback()
def main_callback(
    debug: Annotated[bool, typer.Option("--debug", help="show tracebacks")] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="errors and results only: no progress, no hints")
    ] = False,
    verbose: Annotated[
        bool, typer.Option("--verbose", "-v", help="also one line per finished run")
    ] = False,
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="print the version"),
    ] = False,
) -> None:
    if quiet and verbose:
        raise typer.BadParameter("--quiet and --verbose exclude each other")
    install_signal_handlers()
    STATE.debug = debug
    STATE.verbosity = -1 if quiet else (1 if verbose else 0)


@contextlib.contextmanager
def run_progress(label: str, total: int):
    """Progress for ``total`` runs (none with --quiet; one line per run with --verbose)."""
    with progress(label, total, enabled=STATE.verbosity >= 0) as advance:
        if STATE.verbosity < 1:
            yield advance
            return

        def advance_verbose(row: dict) -> None:
            text = f"{row.get('run_key', '?')} {row.get('controller', '?')}: {row.get('status')}"
            typer.echo(f"{text} {row.get('reason') or ''}".rstrip(), err=True)
            if advance:
                advance(row)

        yield advance_verbose
