"""``npmdm run CONFIG --model ENSEMBLE``: every member's runs, then the experiment's band.

Each member runs as ``npmdm run CONFIG --model MEMBER`` would, into its own folder
(``results/<name>@<member>/``, or ``OUT/<member>/`` with ``--out OUT``); the band of the
published cells (:func:`npmdm_cli.thesis.bands.experiment_bands`) goes to
``results/<name>@<ensemble>/`` (or ``OUT/``): ``band.csv`` and ``bands.json``.

Imported by ``npmdm run`` only when its ``--model`` is an ensemble (pandas, the study).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import typer

from npmdm_cli.calibration import registry
from npmdm_cli.cli.app import say
from npmdm_cli.published.bands import coverage_lines
from npmdm_cli.thesis.bands import experiment_bands


def ensemble_header(path: Path, ens, members: list) -> str:
    """The line printed before an ensemble's runs: its file, members and rule."""
    labels = ", ".join(label for label, _, _ in members)
    return f"ensemble {ens.name} ({path}): members {labels}; rule: {ens.rule}"


def run_members(
    ensemble: tuple,
    name: str,
    out: str | None,
    run_one: Callable[[str, str], None],
    dry_run: bool,
) -> None:
    """Run each member with ``run_one(member_file, out_dir)``, then write the band.

    A member whose runs fail does not stop the others; the command then exits 1 after the
    band is written.
    """
    path, ens, members = ensemble
    say(ensemble_header(path, ens, members))
    parent = Path(out) if out is not None else Path("results")
    dirs = {
        label: parent / label if out is not None else parent / f"{name}@{label}"
        for label, _, _ in members
    }
    failed = []
    for label, file, _ in members:
        try:
            run_one(str(file), "" if dry_run else str(dirs[label]))
        except typer.Exit as exc:
            if exc.exit_code != 1:
                raise
            failed.append(label)
    if dry_run:
        return
    band_dir = parent if out is not None else parent / f"{name}@{path.stem}"
    stats = experiment_bands(dirs, band_dir, registry.ensemble_record(path, ens, members))
    if stats is None:
        say(f"{name}: names no thesis table: no band")
    else:
        for line in coverage_lines(stats):
            say(line)
        say(f"-> {band_dir / 'band.csv'}, {band_dir / 'bands.json'}")
    if failed:
        typer.echo(f"failed runs under member {', '.join(failed)}", err=True)
        raise typer.Exit(1)
