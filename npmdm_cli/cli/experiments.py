"""``npmdm run`` and ``npmdm reproduce``: an experiment's run matrix, the thesis catalogue."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.analysis.labels import key_label
from npmdm_cli.cli.app import STATE, UsageError, app, guarded, run_progress, say
from npmdm_cli.progress import plural

#: ``--jobs`` of run and reproduce.
JobsOption = Annotated[
    int,
    typer.Option(
        "--jobs",
        "-j",
        min=1,
        help="parallel workers: numba threads, or Python threads for runs that keep traces "
        "(capped at the runs and CPUs; results identical to --jobs 1)",
    ),
]


#: What a config that leaves a key out runs with: ``(dotted key, description)``. A minimal
#: config is the nominal simulation (Section 4.1): Table 10 plant, Table 1 design model, no
#: sensor noise (Section 4.2 adds it) and no DOB (Chapter 5 adds it).
DEFAULTS_NAMED = (
    ("plant.parameters", "plant table10"),
    ("design.parameters", "design model table1"),
    ("sensor.noise_std_m", "no sensor noise"),
    ("dob.kind", "no DOB"),
    ("sample_time_s", "sample time 1e-4 s"),
    ("metrics.window_s", "metric window min(1 s, duration/2) to the end"),
)


def _has(raw: dict, dotted: str) -> bool:
    """Whether the config gives ``dotted`` itself or sweeps it."""
    sweep = raw.get("sweep") if isinstance(raw.get("sweep"), dict) else {}
    for part in ("product", "zip"):
        if isinstance(sweep.get(part), dict) and dotted in sweep[part]:
            return True
    node: object = raw
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return False
        node = node[key]
    return True


def relied_defaults(raw: dict) -> list[str]:
    """The :data:`DEFAULTS_NAMED` that the config (after ``--set``) leaves to their default."""
    return [text for key, text in DEFAULTS_NAMED if not _has(raw, key)]


@app.command("run")
@guarded
def run_cmd(
    config: Annotated[Path, typer.Argument(help="config file")],
    out: Annotated[
        str | None,
        typer.Option(
            "--out",
            help="results dir (default results/<name>, with --model results/<name>@<model>)",
        ),
    ] = None,
    jobs: JobsOption = 1,
    sets: Annotated[list[str] | None, typer.Option("--set", help="KEY=VALUE override")] = None,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="list the run matrix only")] = False,
    save_traces: Annotated[
        bool, typer.Option("--save-traces", help="keep signals per run")
    ] = False,
    force: Annotated[bool, typer.Option("--force", help="recompute finished runs")] = False,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Dask scheduler address, or 'local' for an embedded LocalCluster "
            "(needs npmdm[dask])",
        ),
    ] = None,
    model: Annotated[
        str | None,
        typer.Option(
            "--model", help="apply a machine model: a name (npmdm models) or an overlay file"
        ),
    ] = None,
    controller_overlay: Annotated[
        Path | None,
        typer.Option(
            "--controller-overlay",
            help="apply a tuned controller (the overlay npmdm tune writes) to its preset",
        ),
    ] = None,
) -> None:
    """Run every experiment of CONFIG's run matrix and write runs.csv and manifest.json.

    A config that leaves the plant, design model, sensor noise, DOB, sample time or metric
    window out says so in one line first (validate --resolved shows every default).
    """
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.calibration.run_setup import prepare_run
    from npmdm_cli.study.experiment import build_runs, run_experiment

    if model is not None:
        from npmdm_cli.calibration import registry  # pandas: --model

        ensemble = registry.load_ensemble(model, Path("configs"))
        if ensemble is not None:  # each member as its own run, then the band
            from npmdm_cli.cli.ensemble import run_members

            def one(member: str, member_out: str) -> None:
                run_cmd(config, member_out or out, jobs, sets, dry_run, save_traces, force,
                        scheduler, member, controller_overlay)  # fmt: skip

            run_members(ensemble, build_runs(config, sets)[3], out, one, dry_run)
            return
        before = registry.resolved_dump(config, sets)
        mine = {item.partition("=")[0].strip() for item in sets or []}
    setup = prepare_run(config, sets, model=model, controller_overlay=controller_overlay)
    raw, base, runs, name, sets = setup.raw, setup.base, setup.runs, setup.name, setup.sets
    record, ov_path, ov = setup.record, setup.model_path, setup.model_overlay
    for line in setup.tuned_lines:
        say(line)

    def describe_model() -> None:
        """What the model changes (stdout) and where the set-up differs (stderr)."""
        if model is None:
            return
        say(registry.header_line(ov_path, ov))
        for line in registry.change_lines(ov, Path(config).stem, before, mine):
            say(line)
        for line in registry.setup_warnings(ov, Path(config).stem, registry.setup_of(base, raw)):
            typer.echo(line, err=True)

    if dry_run:
        describe_model()
        keys = list(runs[0].swept) if runs else []
        heads = [key_label(k) for k in keys]
        widths = [
            max(len(h), *(len(str(r.swept[k])) for r in runs))
            for h, k in zip(heads, keys, strict=True)
        ]
        typer.echo("run_key           controller        " + "  ".join(
            h.ljust(w) for h, w in zip(heads, widths, strict=True)).rstrip())  # fmt: skip
        for r in runs:
            vals = "  ".join(f"{r.swept[k]!s}".ljust(w) for k, w in zip(keys, widths, strict=True))
            typer.echo(f"{r.key}  {r.controller:<16}  {vals}".rstrip())
        n_scen = len(runs) // len(base.controllers)
        typer.echo(
            f"{plural(len(runs), 'run')} ({plural(len(base.controllers), 'controller')} x "
            f"{plural(n_scen, 'scenario')})"
        )
        return
    out_dir = setup.results_folder(out)
    describe_model()
    relied = relied_defaults(raw)
    if relied:
        say(f"{name}: defaults: {', '.join(relied)} (npmdm validate {config} --resolved)")
    with run_progress(name, len(runs)) as advance:
        frame, manifest = run_experiment(
            config,
            runs,
            raw,
            base,
            name,
            out_dir,
            jobs=jobs,
            force=force,
            save_traces=save_traces,
            sets=sets,
            on_done=advance,
            scheduler=scheduler,
            model=record,
            controller_overlay=setup.tuned,
        )
    n_failed = manifest["n_failed"]
    typer.echo(
        f"{name}: {plural(len(runs), 'run')} ({manifest['n_computed']} computed, "
        f"{manifest['n_reused']} reused, {n_failed} failed) in {manifest['wall_s']:.1f} s "
        f"-> {out_dir / 'runs.csv'}"
    )
    band = (ov.scores.get("cross_validated") or {}).get("band") if record else None
    if band:  # a cross-validated model: every published cell gets its conformal band
        from npmdm_cli.published.bands import coverage_lines
        from npmdm_cli.thesis.bands import experiment_conformal_bands

        stats = experiment_conformal_bands(out_dir, band, record)
        if stats is not None:
            say(f"conformal band at {100 * band['level']:.0f} % (in-sample coverage):")
            for line in coverage_lines(stats, "conformal band (in-sample)"):
                say(line)
            say(f"-> {out_dir / 'band.csv'}, {out_dir / 'bands.json'}")
    say(f"next: npmdm report {out_dir}")
    if n_failed:
        for _, row in frame[frame["status"] != "ok"].iterrows():
            typer.echo(f"failed: {row['run_key']} {row['controller']}: {row['reason']}", err=True)
        raise typer.Exit(1)


@app.command("reproduce")
@guarded
def reproduce_cmd(
    only: Annotated[
        str | None, typer.Option("--only", help="tables to reproduce, e.g. '2,3,13'")
    ] = None,
    jobs: JobsOption = 1,
    do_check: Annotated[
        bool, typer.Option("--check", help="exit 1 on any regression against configs/expected/")
    ] = False,
    update_expected: Annotated[
        bool, typer.Option("--update-expected", help="write the expectation from this run")
    ] = False,
    configs: Annotated[
        Path | None,
        typer.Option(
            "--configs", metavar="DIR", help="catalogue dir (default: the one shipped with npmdm)"
        ),
    ] = None,
    results: Annotated[
        Path | None,
        typer.Option(
            "--results",
            help="folder of the catalogue's results and report (default results/reproduction, "
            "with --controller-overlay results/reproduction+<its name>; a --model's runs "
            "under its models/<model>/)",
        ),
    ] = None,
    model: Annotated[
        str | None,
        typer.Option(
            "--model", help="also run on a machine model: a name (npmdm models) or an overlay file"
        ),
    ] = None,
    controller_overlay: Annotated[
        Path | None,
        typer.Option(
            "--controller-overlay",
            help="run a tuned controller (the overlay npmdm tune writes) in place of its preset "
            "(with --model on the model too)",
        ),
    ] = None,
) -> None:
    """Run the catalogue of published experiments, report, and check the thesis's claims."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.thesis.reproduce import reproduce
    from npmdm_cli.thesis.runs import CatalogueError

    if do_check and update_expected:
        raise UsageError("--check with --update-expected would check a run against itself")
    tables = None
    if only:
        try:
            tables = [int(x) for x in only.replace(" ", "").split(",") if x]
        except ValueError:
            raise UsageError(f"--only {only!r}: expected table numbers like '2,3,13'") from None
    if results is None:
        results = Path("results/reproduction")
        if controller_overlay is not None:
            from npmdm_cli.config.controller_overlay import read_controller_overlay

            name = read_controller_overlay(controller_overlay).name
            results = Path(f"results/reproduction+{name}")
    if model is not None:  # what the model changes, before any run (an unknown one fails here)
        from npmdm_cli.calibration import registry

        where = Path("configs") if configs is None else configs
        ensemble = registry.load_ensemble(model, where)
        if ensemble is not None:
            from npmdm_cli.cli.ensemble import ensemble_header

            say(ensemble_header(*ensemble))
        for ov_path, ov in (
            [(f, o) for _, f, o in ensemble[2]] if ensemble else [registry.load(model, where)]
        ):
            say(registry.header_line(ov_path, ov))
            for line in registry.change_lines(ov, None):
                say(line)
    try:
        code = reproduce(
            configs,
            results,
            only=tables,
            jobs=jobs,
            do_check=do_check,
            update_expected=update_expected,
            echo=say,
            progress=run_progress,
            show_rows=True if only or STATE.verbosity > 0 else None,
            model=model,
            controller_overlay=controller_overlay,
        )
    except CatalogueError as exc:
        raise UsageError(str(exc)) from None
    if code:
        raise typer.Exit(code)
