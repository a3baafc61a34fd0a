"""``npmdm bench``: the compiled kernel's speed per preset (Figure 58 with ``--full``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import UsageError, app, guarded, say
from npmdm_cli.control.presets import PRESETS


@app.command("bench")
@guarded
def bench_cmd(
    as_json: Annotated[
        bool, typer.Option("--json", help="print the per-preset rows as JSON")
    ] = False,
    duration: Annotated[
        float, typer.Option("--duration", min=0.01, help="simulated s per kernel run")
    ] = 0.5,
    repeat: Annotated[int, typer.Option("--repeat", min=1, help="timed repetitions (best)")] = 15,
    preset: Annotated[
        list[str] | None, typer.Option("--preset", help="only these presets (repeatable)")
    ] = None,
    full: Annotated[
        bool,
        typer.Option(
            "--full",
            help="also the plant alone, the pure-Python twin and solve_ivp (needs a source "
            "checkout: benchmarks/ and tests/reference/)",
        ),
    ] = False,
    benchmarks: Annotated[
        Path | None,
        typer.Option("--benchmarks", help="the repository's benchmarks/ folder (default: found)"),
    ] = None,
    python_duration: Annotated[
        float, typer.Option("--python-duration", min=0.001, help="simulated s, Python loop")
    ] = 0.02,
    ivp_duration: Annotated[
        float, typer.Option("--ivp-duration", min=0.001, help="simulated s, solve_ivp")
    ] = 0.01,
) -> None:
    """Compiled kernel speed per preset; --full adds a checkout's baselines (Figure 58).

    The whole suite (compile time, memory, batch speed-up) is ``python benchmarks/run_all.py``
    in a checkout.
    """
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli import bench as B

    unknown = [p for p in preset or [] if p not in PRESETS]
    if unknown:
        raise UsageError(f"unknown preset(s) {unknown}; choose from {sorted(PRESETS)}")
    try:
        suite_dir = B.find_benchmarks(benchmarks)
    except FileNotFoundError as exc:
        raise UsageError(str(exc)) from None
    if full and suite_dir is None:
        raise UsageError(f"--full: {B.NO_SUITE}")
    if full:
        S = B.load_suite(suite_dir)
        rows = S.bench(duration, repeat, python_duration, ivp_duration, 2, True, presets=preset)
        text = S.report_text(S.short_report(rows, duration, repeat, python_duration, ivp_duration))
    else:
        rows = B.kernel_rows(duration, repeat, preset)
        text = B.kernel_table(rows)
    if as_json:
        typer.echo(json.dumps(rows, indent=2, default=float))
        return
    typer.echo(text)
    if not full:  # a hint: -q leaves it out
        say(B.NO_SUITE if suite_dir is None else f"baselines: npmdm bench --full ({suite_dir})")
