"""``npmdm metrics``, ``npmdm identify friction``, ``npmdm export-trace``: measured logs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import app, guarded
from npmdm_cli.cli.conventions import NpmdmGroup

_MapOpt = Annotated[
    list[str] | None,
    typer.Option("--map", help="canonical=column, e.g. 'y=ypos,t=time' (repeatable)"),
]
_UnitOpt = Annotated[str, typer.Option("--unit", help="unit of position columns: m, um, nm")]
_ResampleOpt = Annotated[
    bool, typer.Option("--resample", help="interpolate a non-uniform log onto a uniform grid")
]
identify_app = typer.Typer(
    cls=NpmdmGroup, no_args_is_help=True, help="Identify plant parameters from a log."
)
app.add_typer(identify_app, name="identify")


@app.command("metrics")
@guarded
def metrics_cmd(
    log: Annotated[Path, typer.Argument(help="CSV log: t, r, y [, u, u_ad, u_dob]")],
    out: Annotated[Path | None, typer.Option("--out", help="default results/log_<stem>")] = None,
    maps: _MapOpt = None,
    unit: _UnitOpt = "m",
    resample: _ResampleOpt = False,
    start: Annotated[
        float | None,
        typer.Option(
            "--start",
            help="metric window start in s (default as npmdm run: min(1 s, duration/2) "
            "after the first sample)",
        ),
    ] = None,
    end: Annotated[
        float | None, typer.Option("--end", help="metric window end in s (default: the end)")
    ] = None,
    label: Annotated[str | None, typer.Option("--label", help="controller label")] = None,
) -> None:
    """Metrics, tables and plots of a measured trace, as for a simulated run.

    A trace exported by export-trace is evaluated over its run's metric window (recorded in
    its header) unless --start/--end say otherwise; a decimated trace gets a warning.
    """
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.logs.commands import metrics_command

    for line in metrics_command(log, out, maps, unit, resample, start, end, label):
        typer.echo(line, err=line.startswith("warning:"))


@identify_app.command("friction")
@guarded
def identify_friction_cmd(
    log: Annotated[Path, typer.Argument(help="CSV log: t, y (or x), u [, r]")],
    out: Annotated[
        Path | None, typer.Option("--out", help="default results/identify_<stem>")
    ] = None,
    maps: _MapOpt = None,
    unit: _UnitOpt = "m",
    resample: _ResampleOpt = False,
    parameters: Annotated[
        str, typer.Option("--parameters", help="k_m k_r and d from: table1, table10")
    ] = "table1",
    force_gain: Annotated[
        float | None, typer.Option("--force-gain", help="k_m k_r (N per unit u)")
    ] = None,
    stiffness: Annotated[str, typer.Option("--stiffness", help="c in N/m, or 'fit'")] = "fit",
    damping: Annotated[float | None, typer.Option("--damping", help="d subtracted (N s/m)")] = None,
    sign: Annotated[str, typer.Option("--sign", help="sign in Eq. (3): exact, atan")] = "exact",
    k_atg: Annotated[float, typer.Option("--k-atg", help="slope of the atan sign")] = 100.0,
    trim: Annotated[float, typer.Option("--trim", help="fraction cut at each window end")] = 0.2,
) -> None:
    """Fit the Stribeck friction (Eq. 3) with 95 % CIs to a constant-velocity log."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.logs.commands import identify_friction_command

    lines = identify_friction_command(
        log, out, maps, unit, resample, parameters, force_gain, stiffness, damping, sign,
        k_atg, trim,
    )  # fmt: skip
    for line in lines:
        typer.echo(line)


@app.command("export-trace")
@guarded
def export_trace_cmd(
    trace: Annotated[Path, typer.Argument(help="traces/<run_key>.npz of npmdm run --save-traces")],
    out: Annotated[Path | None, typer.Option("--out", help="CSV (default beside the .npz)")] = None,
    unit: _UnitOpt = "m",
) -> None:
    """Write a simulated run's trace as a CSV log (the input of metrics / identify)."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.logs.commands import export_trace_command

    for line in export_trace_command(trace, out, unit):
        typer.echo(line)
