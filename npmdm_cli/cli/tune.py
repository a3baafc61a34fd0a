"""``npmdm tune``: tune a controller on the simulated machine, judged on held-out scenarios."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import _fail, app, guarded


@app.command("tune")
@guarded
def tune_cmd(
    config: Annotated[Path, typer.Argument(help="tuning config (configs/tune/)")],
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="parallel workers")] = 1,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler address or 'local'")
    ] = None,
    budget: Annotated[
        int | None, typer.Option("--budget", min=1, help="override optimiser.max_evaluations")
    ] = None,
    results: Annotated[Path, typer.Option("--results", help="results root")] = Path("results"),
    do_check: Annotated[
        bool,
        typer.Option("--check", help="exit 1 if the comparison drifts from configs/tune/expected/"),
    ] = False,
    update_expected: Annotated[
        bool, typer.Option("--update-expected", help="write the expectation from this run")
    ] = False,
) -> None:
    """Tune a controller on machine models, judged on held-out scenarios.

    Gains, design and DOB are searched on the training scenarios; Table 12's controller and
    the tuned one are compared on training and held-out; the overlay written is what
    `npmdm run --controller-overlay` applies.
    """
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.calibration.session import CalibrationInterrupted
    from npmdm_cli.tuning import check, session

    try:
        doc = session.tune(config, results_root=results, jobs=jobs, scheduler=scheduler,
                           max_evaluations=budget, echo=typer.echo)  # fmt: skip
    except session.TuningFailed as exc:
        _fail([f"npmdm: {exc}"], 1)
    except CalibrationInterrupted as exc:  # SIGINT 130, SIGTERM 143
        where = (
            f"the best point so far is in {exc.json_path} and its overlay"
            if exc.json_path is not None
            else "no evaluation had finished"
        )
        _fail([f"npmdm: interrupted; {where}"], 128 + exc.signum)
    out_dir = Path(results) / doc["name"]
    if update_expected:
        check.update_expected(config, out_dir, echo=typer.echo)
    if do_check and check.check(config, out_dir, echo=typer.echo):
        raise typer.Exit(1)
