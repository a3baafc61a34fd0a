"""The ``npmdm`` command line: validate, design, run and report experiments.

One module per command group, each registering its commands on :data:`app`
(:mod:`npmdm_cli.cli.app`, which also holds the options and the error guard):
:mod:`~npmdm_cli.cli.configs` (validate, design), :mod:`~npmdm_cli.cli.presets`, :mod:`~npmdm_cli.cli.experiments` (run,
reproduce), :mod:`~npmdm_cli.cli.calibrate`, :mod:`~npmdm_cli.cli.report`,
:mod:`~npmdm_cli.cli.bench` and :mod:`~npmdm_cli.cli.logs` (metrics, identify, export-trace).
The console script is ``npmdm_cli.cli:main``; ``python -m npmdm_cli.cli`` runs the same.

Exit codes: 0 success; 1 some run failed (the others still finish and are written);
2 usage or configuration error, or a file that cannot be read or written (one line per
problem, no traceback unless ``--debug``); 130 / 143 after SIGINT / SIGTERM; 141 when the
reader of stdout is gone (see :mod:`npmdm_cli.cli.app`).
"""

from __future__ import annotations

import typer

from npmdm_cli.cli.app import STATE, UsageError, app, guarded, say
from npmdm_cli.fingerprint import __version__

# Import order = registration order = the order of `npmdm --help`.
# isort: off
from npmdm_cli.cli.configs import design_cmd, validate_cmd
from npmdm_cli.cli.presets import presets_cmd
from npmdm_cli.cli.experiments import reproduce_cmd, run_cmd
from npmdm_cli.cli.calibrate import calibrate_cmd
from npmdm_cli.cli.tune import tune_cmd
from npmdm_cli.cli.models import models_cmd
from npmdm_cli.cli.report import report_cmd
from npmdm_cli.cli.bench import bench_cmd
from npmdm_cli.cli.logs import export_trace_cmd, identify_friction_cmd, metrics_cmd
# isort: on


@app.command("version")
def version_cmd() -> None:
    """Print the package version."""
    typer.echo(__version__)


def main() -> None:
    """Console-script entry point."""
    app()


__all__ = [
    "STATE",
    "UsageError",
    "app",
    "bench_cmd",
    "calibrate_cmd",
    "design_cmd",
    "export_trace_cmd",
    "guarded",
    "identify_friction_cmd",
    "main",
    "metrics_cmd",
    "models_cmd",
    "presets_cmd",
    "report_cmd",
    "reproduce_cmd",
    "run_cmd",
    "tune_cmd",
    "say",
    "validate_cmd",
    "version_cmd",
]
