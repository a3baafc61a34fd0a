"""``npmdm models``: the machine models that ship with npmdm, one line each."""

from __future__ import annotations

import typer

from npmdm_cli.cli.app import app, guarded


@app.command("models")
@guarded
def models_cmd() -> None:
    """List the shipped machine models: status, training and hold-out scores, what each
    was fitted on (use one with run/reproduce --model NAME)."""
    from npmdm_cli.calibration.registry import listing

    for line in listing():
        typer.echo(line)
