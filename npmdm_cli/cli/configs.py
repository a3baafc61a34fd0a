"""``npmdm validate`` and ``npmdm design``: check a config, print its design (Section 1.4.4).

``validate --resolved`` prints the config as the runs see it, every default filled in, the
controllers' features, gains and ``omega`` included (from their preset, Table 12).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from npmdm_cli.cli.app import _fail, app, guarded
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.progress import plural


def resolved_yaml(cfg) -> str:
    """:func:`npmdm_cli.study.experiment.resolved_config` as YAML (block style, short lists on one line)."""
    import yaml

    from npmdm_cli.study.experiment import resolved_config

    return yaml.safe_dump(resolved_config(cfg), sort_keys=False, default_flow_style=None)


@app.command("validate")
@guarded
def validate_cmd(
    configs: Annotated[list[Path], typer.Argument(help="config files")],
    sets: Annotated[list[str] | None, typer.Option("--set", help="KEY=VALUE override")] = None,
    resolved: Annotated[
        bool,
        typer.Option("--resolved", help="print each config as YAML with every default filled in"),
    ] = False,
) -> None:
    """Validate config files (and their whole run matrix)."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.study.experiment import build_runs

    problems: list[str] = []
    for path in configs:
        try:
            _, base, runs, _ = build_runs(path, sets)
        except ConfigError as exc:
            problems.extend(exc.problems)
            continue
        if resolved:  # the status line as a YAML comment: the output stays one document each
            typer.echo(f"# {path}: ok ({plural(len(runs), 'run')})")
            typer.echo(resolved_yaml(base), nl=False)
            if len(configs) > 1:
                typer.echo("---")
        else:
            typer.echo(f"{path}: ok ({plural(len(runs), 'run')})")
    if problems:
        _fail(problems)


@app.command("design")
@guarded
def design_cmd(
    config: Annotated[Path, typer.Argument(help="config file")],
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
    sets: Annotated[list[str] | None, typer.Option("--set", help="KEY=VALUE override")] = None,
) -> None:
    """Print the PI-SFC, feed-forward and reference-model design (Section 1.4.4, Appendix A.1)."""
    # late: the command's machinery stays out of `npmdm --help`
    from npmdm_cli.control.design import DesignError
    from npmdm_cli.study.designs import make_design
    from npmdm_cli.study.experiment import load_config
    from npmdm_cli.study.matrix import validate

    raw, lines, _ = load_config(config, sets)
    cfg = validate(raw, str(config), lines)
    try:
        d = make_design(cfg)
    except DesignError as exc:
        raise ConfigError([f"{config}: design: {exc}"]) from None
    if as_json:
        typer.echo(json.dumps(d.to_dict(), indent=2))
        return
    import numpy as np  # late: only to print the design

    np.set_printoptions(precision=6, suppress=False, linewidth=100)
    typer.echo(
        f"design model: {cfg.design.parameters}  Q_lqr=diag{cfg.design.q_lqr}  R_lqr={cfg.design.r_lqr}"
    )
    typer.echo(f"k_tilde (Eq. 17) = {d.k_tilde}")
    typer.echo(f"k       (Eq. 20) = {d.k}")
    typer.echo(f"k_I     (Eq. 21) = {d.k_I:.6g}")
    typer.echo(f"k_p     (Eq. 24) = {d.k_p:.6g}")
    typer.echo(f"poles   (Eq. 13) = {np.round(d.poles, 3)}")
    typer.echo(f"K_f     (Eq. 26) = {d.K_f}")
    typer.echo(f"K_f~    (Eq. 31) = {d.K_f_tilde}")
    typer.echo(f"A_m     (Eq. 42) =\n{d.A_m}")
    typer.echo(f"B_m     (Eq. 43) = {d.B_m}")
    typer.echo(f"B_mf    (Eq. 67) =\n{d.B_mf}")
    typer.echo(f"P       (Eq. 44) =\n{d.P}")
