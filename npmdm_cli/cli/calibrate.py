"""``npmdm calibrate``: fit free config parameters to published cells."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import _fail, app, guarded


@app.command("calibrate")
@guarded
def calibrate_cmd(
    config: Annotated[Path, typer.Argument(help="calibration config (configs/calibration/)")],
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="parallel workers")] = 1,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler address or 'local'")
    ] = None,
    do_check: Annotated[
        bool, typer.Option("--check", help="evaluate the committed overlay; exit 1 on drift")
    ] = False,
    budget: Annotated[
        int | None, typer.Option("--budget", min=1, help="override optimiser.max_evaluations (and per fold)")
    ] = None,
    no_holdout: Annotated[
        bool, typer.Option("--no-holdout", help="skip the hold-out evaluation")
    ] = False,
    fold: Annotated[
        list[str] | None,
        typer.Option(
            "--fold",
            metavar="NAME",
            help="cross-validation: run only this fold (repeatable), no fit on every fold",
        ),
    ] = None,
    results: Annotated[Path, typer.Option("--results", help="results root")] = Path("results"),
) -> None:
    """Fit free config parameters to published cells (train / hold-out protocol)."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.calibration import session

    if do_check:
        code = session.check(
            config, jobs=jobs, scheduler=scheduler, results_root=results, echo=typer.echo
        )
        raise typer.Exit(code)
    try:
        session.calibrate(
            config, results_root=results, jobs=jobs, scheduler=scheduler,
            max_evaluations=budget, holdout=not no_holdout, echo=typer.echo,
            folds=fold or None,
        )  # fmt: skip
    except session.CalibrationFailed as exc:  # nothing fitted: exit 1, no overlay
        _fail([f"npmdm: {exc}"], 1)
    except session.CalibrationInterrupted as exc:  # SIGINT 130, SIGTERM 143
        where = (
            f"the best point so far is in {exc.json_path}"
            if exc.json_path is not None
            else "no evaluation had finished"
        )
        _fail([f"npmdm: interrupted; {where}"], 128 + exc.signum)
