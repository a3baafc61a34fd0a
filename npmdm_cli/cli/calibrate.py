"""``npmdm calibrate``: fit free config parameters to published cells."""

from __future__ import annotations

import json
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
        int | None,
        typer.Option("--budget", min=1, help="override optimiser.max_evaluations (and per fold)"),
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
    except session.CalibrationFailed as exc:  # bounds where every point fails: no overlay
        _fail([f"npmdm: {exc}"], 2)
    except session.CalibrationInterrupted as exc:  # SIGINT 130, SIGTERM 143
        where = (
            f"the best point so far is in {exc.json_path}"
            if exc.json_path is not None
            else "no evaluation had finished"
        )
        _fail([f"npmdm: interrupted; {where}"], 128 + exc.signum)


@app.command("crossval")
@guarded
def crossval_cmd(
    results: Annotated[
        list[Path],
        typer.Argument(
            metavar="RESULTS", help="calibration.json of cross-validations (or their folders)"
        ),
    ],
    tolerance: Annotated[
        float,
        typer.Option(
            "--tolerance", min=0.0, help="ensemble: adaptive median |log10| within this of the best"
        ),
    ] = 0.05,
    level: Annotated[
        float,
        typer.Option("--level", min=0.5, max=0.99, help="coverage level of the conformal bands"),
    ] = 0.8,
    out: Annotated[
        Path | None,
        typer.Option("--out", metavar="DIR", help="write crossval.json and band.csv here"),
    ] = None,
) -> None:
    """Compare cross-validated machine models: scores per structure, their bands and the
    claims judged on their out-of-fold predictions."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.calibration.cv_claims import (
        NoOutOfFold,
        claims_record,
        claims_table,
        compare_lines,
    )
    from npmdm_cli.calibration.folds import compare, conformal_lines
    from npmdm_cli.calibration.output import write_json
    from npmdm_cli.published.bands import coverage_lines

    docs, claims = {}, {}
    for path in results:
        path = path / "calibration.json" if path.is_dir() else path
        try:
            doc = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            _fail([f"npmdm: {path}: cannot read a calibration.json ({exc.__class__.__name__})"], 2)
        if not isinstance(doc, dict) or not doc.get("folds"):
            _fail(
                [
                    f"npmdm: {path}: no cross-validation folds (run npmdm calibrate on a config with cross_validation)"
                ],
                2,
            )
        try:
            claims[str(doc.get("name") or path.parent.name)] = claims_record(
                doc["folds"], (doc.get("cross_validation") or {}).get("looked_at", [])
            )
        except NoOutOfFold as exc:
            _fail([f"npmdm: {path}: {exc}"], 2)
        except (KeyError, AttributeError, TypeError, ValueError) as exc:  # a malformed record
            why = f"{exc.__class__.__name__}: {exc}"[:120]
            _fail([f"npmdm: {path}: not a cross-validation record npmdm wrote ({why})"], 2)
        docs[str(doc.get("name") or path.parent.name)] = doc
    try:
        res = compare(docs, tolerance, level)
    except (KeyError, AttributeError, TypeError, ValueError) as exc:
        why = f"{exc.__class__.__name__}: {exc}"[:120]
        _fail([f"npmdm: crossval: a record is not one npmdm wrote ({why})"], 2)
    typer.echo(
        f"common folds (finished by all, looked at by none): {', '.join(res['common_folds']) or '(none)'}"
    )
    head = f"{'structure':<22} {'params':>6}  {'scored folds':<28} {'adaptive':>9} {'high-mot.':>9} {'baseline':>9} {'common':>8}"
    typer.echo(head)
    for name, s in res["structures"].items():
        sc, cm = s["scores"], s["common"]

        def f(d):
            return f"x{d['median_factor']:.2f}" if d and "median_factor" in d else "-"

        member = " *" if name in res["members"] else ""
        typer.echo(
            f"{name:<22} {len(s['parameters']):>6}  {','.join(sc['scored_folds']):<28} "
            f"{f(sc['adaptive']):>9} {f(sc['high_motion_adaptive']):>9} {f(sc['baseline']):>9} "
            f"{f(cm.get('adaptive')):>8}{member}"
        )
    typer.echo(
        f"* within {tolerance:g} (|log10|) of the best adaptive median on the common folds: "
        f"the ensemble; its band over the members' out-of-fold predictions:"
    )
    if "band" in res:
        for line in coverage_lines(res["band"]):
            typer.echo(line)
    for line in conformal_lines(res, level):
        typer.echo(line)
    for line in compare_lines(claims):
        typer.echo(line)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        cells = res.pop("band_cells", None)
        if cells is not None:
            cells.to_csv(out / "band.csv", index=False)
        res["claims"] = claims
        write_json(out / "crossval.json", res)
        claims_table(claims).to_csv(out / "claims.csv", index=False)
        typer.echo(f"-> {out / 'crossval.json'}, {out / 'band.csv'}, {out / 'claims.csv'}")
