"""The ``npmdm`` command line: validate, design, run and report experiments.

One module per command group, each registering its commands on :data:`app`
(:mod:`npmdm_cli.cli.app`, which also holds the options and the error guard):
:mod:`~npmdm_cli.cli.configs` (validate, design), :mod:`~npmdm_cli.cli.presets`, :mod:`~npmdm_cli.cli.experiments` (run,
reproduce), :mod:`~npmdm_cli.cli.calibrate`, :mod:`~npmdm_cli.cli.report`,
:mod:`~npmdm_cli.cli.bench` and :mod:`~npmdm_cli.cli.logs` (metrics, identify, export-trace).
The console script is ``npmdm_cli.cli:main``; ``python -m npmdm_cli`` and
``python -m npmdm_cli.cli`` run the same. The package holds :data:`app` with every command
registered, :func:`main` and ``npmdm version``; each command is imported from its module.

Exit codes: 0 success; 1 some run failed (the others still finish and are written);
2 usage or configuration error, or a file that cannot be read or written (one line per
problem, no traceback unless ``--debug``); 130 / 143 after SIGINT / SIGTERM; 141 when the
reader of stdout is gone (see :mod:`npmdm_cli.cli.app`).
"""

from __future__ import annotations

import typer

from npmdm_cli.cli.app import app
from npmdm_cli.fingerprint import __version__

# Each command module registers its commands on `app` when imported.
# Import order = registration order = the order of `npmdm --help`.
# isort: off
from npmdm_cli.cli import (  # noqa: F401
    configs,
    presets,
    experiments,
    calibrate,
    tune,
    models,
    report,
    bench,
    logs,
)
# isort: on


@app.command("version")
def version_cmd() -> None:
    """Print the package version."""
    typer.echo(__version__)


def main() -> None:
    """Console-script entry point."""
    app()


__all__ = ["app", "main", "version_cmd"]
