"""``npmdm presets [NAME]``: every controller preset with its law, features, gains and parameters.

The gains are those of Table 12 as :data:`npmdm_cli.control.presets.PRESETS` holds them;
the law parameters are the defaults of the law's config schema
(:mod:`npmdm_cli.control.laws`), which a controller entry overrides by key.
"""

from __future__ import annotations

import difflib
from typing import Annotated

import typer

from npmdm_cli.cli.app import UsageError, app, guarded


def preset_rows() -> list[dict]:
    """One dict per preset: ``preset, law, features, gains, omega, parameters, observer``.

    ``gains`` are Gamma (integral laws) or K (derivative-free), one per feature; ``omega``
    is the Omega_1 / Xi diagonal of Eq. (103) (derivative-free presets only, else None);
    ``parameters`` maps each of the law's own parameters to its default.
    """
    from npmdm_cli.control.laws import MODULES
    from npmdm_cli.control.laws.options import OBSERVER_PRESETS
    from npmdm_cli.control.presets import PRESETS

    configs = {m.NAME: m.Config for m in MODULES}
    rows = []
    for name, (law, features, gains, omega) in PRESETS.items():
        schema = configs[law]
        params = {field: schema.model_fields[field].default for field, _ in schema.KERNEL_PARAMS}
        rows.append(
            {
                "preset": name,
                "law": law,
                "features": list(features),
                "gains": list(gains),
                "omega": list(omega) if omega is not None else None,
                "parameters": params,
                "observer": name in OBSERVER_PRESETS,
            }
        )
    return rows


def find_preset(name: str, rows: list[dict]) -> dict:
    """The row of preset ``name``; a :class:`UsageError` with suggestions if there is none."""
    names = [row["preset"] for row in rows]
    if name in names:
        return rows[names.index(name)]
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    raise UsageError(f"unknown preset {name!r}{hint} (npmdm presets lists them)")


def _num(value: float) -> str:
    """``1e+06`` as ``1e6``: short enough for a table column."""
    return f"{value:g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def _omega_text(omega: list[float]) -> str:
    if len(set(omega)) == 1:
        return f"omega={_num(omega[0])} (each)"
    return "omega=[" + ", ".join(_num(w) for w in omega) + "]"


def _params_text(row: dict) -> str:
    parts = [f"{k}={_num(v) if isinstance(v, float) else v}" for k, v in row["parameters"].items()]
    if row["omega"] is not None:
        parts.insert(0, _omega_text(row["omega"]))
    if row["observer"]:
        parts.append("observer (Ch. 6)")
    return ", ".join(parts) or "-"


@app.command("presets")
@guarded
def presets_cmd(
    name: Annotated[
        str | None, typer.Argument(metavar="NAME", help="one preset (default: all)")
    ] = None,
) -> None:
    """List the controller presets: law, features, gains (Table 12) and law parameters."""
    from rich import box
    from rich.console import Console
    from rich.table import Table

    rows = preset_rows()
    console = Console(highlight=False)
    if not console.is_terminal:  # a pipe or a file: wide enough for one line per preset
        console = Console(highlight=False, width=130)
    if name is not None:
        row = find_preset(name, rows)
        table = Table(title=f"{row['preset']}: law {row['law']}", box=box.SIMPLE_HEAD)
        table.add_column("feature")
        table.add_column("gain")
        if row["omega"] is not None:
            table.add_column("omega")
        for index, feature in enumerate(row["features"]):
            cells = [feature, _num(row["gains"][index])]
            if row["omega"] is not None:
                cells.append(_num(row["omega"][index]))
            table.add_row(*cells)
        console.print(table)
        for key, value in row["parameters"].items():
            console.print(f"{key} = {value}")
        if row["observer"]:
            console.print("observer: on (observer-based reference model, Ch. 6)")
        console.print(
            "override in a controller entry, e.g. "
            f"{{preset: {row['preset']}, gains: [...]}} (one gain per feature)"
            if row["features"]
            else "no adaptive part: the PI-SFC with feed-forward (Eq. 12, 31)"
        )
        return
    table = Table(title="controller presets (gains: Table 12)", box=box.SIMPLE_HEAD)
    for column in ("preset", "law"):
        table.add_column(column, no_wrap=True)
    for column in ("features", "gains", "law parameters"):
        table.add_column(column, overflow="fold")
    for row in rows:
        table.add_row(
            row["preset"],
            row["law"],
            ", ".join(row["features"]) or "-",
            ", ".join(_num(g) for g in row["gains"]) or "-",
            _params_text(row),
        )
    console.print(table)
    console.print("npmdm presets NAME: one preset, gain by feature")
