"""``npmdm report``: tables, plots and report.html of results."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import UsageError, app, guarded, say
from npmdm_cli.progress import plural


@app.command("report")
@guarded
def report_cmd(
    results_dir: Annotated[
        Path | None,
        typer.Argument(
            help="an experiment's results dir (`npmdm run --out`), or a folder of them "
            "(default: results/)"
        ),
    ] = None,
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="plot in parallel")] = 1,
) -> None:
    """Write tables (rows: swept value, columns: controllers) and plots, and report.html.

    Plots whose inputs have not changed since the last report are kept (content hash).
    Only experiments run as the catalogue gives them enter the verdict and the claims; one
    run with --set, a machine model or another config is listed apart ("not judged").
    """
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.report.pages import report_all, report_experiment
    from npmdm_cli.thesis.runs import catalogue_dir

    root = Path("results") if results_dir is None else results_dir
    try:
        if (root / "runs.csv").exists():
            paths = report_experiment(root, jobs=jobs)
        else:
            paths = report_all(root, jobs=jobs, catalogue=catalogue_dir())
    except (FileNotFoundError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    for p in paths:
        say(str(p), level=1)
    say(f"{plural(len(paths), 'file')} written or up to date")
    typer.echo(f"report: {root / 'report.html'}")
