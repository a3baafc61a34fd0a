"""``npmdm presets [NAME]``: every controller preset with its law, features, gains and parameters.

The gains are those of Table 12 as :data:`npmdm_cli.control.presets.PRESETS` holds them;
the law parameters are the defaults of the law's config schema
(:mod:`npmdm_cli.control.laws`), which a controller entry overrides by key.
"""

from __future__ import annotations

import difflib
from typing import Annotated

import typer

from npmdm_cli.cli.app import UsageError, app, guarded, say
from npmdm_cli.cli.tables import print_table, wrapped
from npmdm_cli.control.presets import PRESETS

#: The parts of ``u_ad`` a feature can belong to, as :func:`feature_parts` names them:
#: ``beta_s`` the matched uncertainty's regressor (``W_s``, Eq. 39), ``u_n`` the nominal
#: control for the unknown input matrix (Eq. 77), ``x~`` and ``Y~`` the input-matrix terms
#: ``K_1e^T x~`` and ``K_2e^T Y~`` of the DFMRAC un (Eq. 135, 180, 184).
PART_LABELS = {
    "beta_s": "beta_s: W_s (Eq. 39)",
    "taylor": "Taylor: W (Eq. 187)",
    "u_n": "u_n: input matrix (Eq. 77)",
    "x~": "x~: K_1e, input matrix (Eq. 135)",
    "Y~": "Y~: K_2e, input matrix (Eq. 180)",
}
_TAYLOR_ONLY = {"x1_sq", "x2_sq", "x1_x2"}


def feature_parts(features: list[str]) -> list[str]:
    """The part of ``u_ad`` (a :data:`PART_LABELS` key) each feature's gain belongs to.

    ``beta_s`` (Eq. 39) comes first; a repeated ``x1``/``x2`` and ``x_i`` are the extended
    state ``x~`` of ``K_1e^T x~`` and ``r, r_dot, r_ddot`` the ``Y~`` of ``K_2e^T Y~``
    (Eq. 180, 184): the DFMRAC un's ``[beta_s; x~; Y~]`` has ``x1`` and ``x2`` twice, once
    each in ``beta_s`` and in ``x~``.
    """
    first = "taylor" if _TAYLOR_ONLY & set(features) else "beta_s"
    seen: set[str] = set()
    parts = []
    for name in features:
        if name in ("r", "r_dot", "r_ddot"):
            parts.append("Y~")
        elif name == "x_i" or (name in seen and name in ("x1", "x2")):
            parts.append("x~")
        elif name == "u_n":
            parts.append("u_n")
        else:
            parts.append(first)
        seen.add(name)
    return parts


def preset_rows() -> list[dict]:
    """One dict per preset: ``preset, law, features, parts, gains, omega, parameters,
    observer``.

    ``gains`` are Gamma (integral laws) or K (derivative-free), one per feature; ``parts``
    the part of ``u_ad`` each feature's gain belongs to (:func:`feature_parts`); ``omega``
    is the Omega_1 / Xi diagonal of Eq. (103) (derivative-free presets only, else None);
    ``parameters`` maps each of the law's own parameters to its default.
    """
    from npmdm_cli.control.laws import MODULES
    from npmdm_cli.control.laws.options import OBSERVER_PRESETS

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
                "parts": feature_parts(list(features)),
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


def _features_text(row: dict) -> str:
    """``x1, x2, ...``, grouped by part when there are several (``beta_s: ...; x~: ...``)."""
    if not row["features"]:
        return "-"
    groups: dict[str, list[str]] = {}
    for feature, part in zip(row["features"], row["parts"], strict=True):
        groups.setdefault(part, []).append(feature)
    if len(groups) == 1:
        return ", ".join(row["features"])
    return "; ".join(f"{part}: {', '.join(names)}" for part, names in groups.items())


def nominal_design_lines() -> list[str]:
    """What the PI-SFC runs with by default: the LQR weights and the DOB (config defaults)."""
    from npmdm_cli.config.sections import DesignConfig, DobConfig

    design, dob = DesignConfig(), DobConfig()
    q = ", ".join(_num(v) for v in design.q_lqr)
    return [
        "no adaptive law: u = u_n, the PI-SFC with feed-forward (Eq. 12, 31)",
        f"nominal design (config design:): model {design.parameters}, LQR Q_lqr = diag({q}), "
        f"R_lqr = {_num(design.r_lqr)} (Eq. 16-19)",
        f"DOB (config dob:): kind {dob.kind} by default; dob.kind: classical uses the cutoff "
        f"{_num(dob.cutoff_rad_s)} rad/s (Eq. 33)",
    ]


def _one_preset(row: dict) -> None:
    if not row["features"]:
        typer.echo(f"{row['preset']}: law {row['law']}")
        for line in nominal_design_lines():
            typer.echo(wrapped(line))
        return
    header = ["feature", "part", "gain"] + (["omega"] if row["omega"] is not None else [])
    cells = []
    for index, (feature, part) in enumerate(zip(row["features"], row["parts"], strict=True)):
        cell = [feature, PART_LABELS[part], _num(row["gains"][index])]
        if row["omega"] is not None:
            cell.append(_num(row["omega"][index]))
        cells.append(cell)
    print_table(f"{row['preset']}: law {row['law']}", header, cells)
    for key, value in row["parameters"].items():
        typer.echo(f"{key} = {value}")
    if row["observer"]:
        typer.echo("observer: on (observer-based reference model, Ch. 6)")
    say(
        wrapped(
            f"override in a controller entry, e.g. {{preset: {row['preset']}, gains: [...]}} "
            "(one gain per feature, in this order)"
        )
    )


@app.command("presets")
@guarded
def presets_cmd(
    name: Annotated[
        str | None, typer.Argument(metavar="NAME", help="one preset (default: all)")
    ] = None,
) -> None:
    """List the controller presets: law, features, gains (Table 12) and law parameters."""
    rows = preset_rows()
    if name is not None:
        _one_preset(find_preset(name, rows))
        return
    cells = [
        [
            row["preset"],
            row["law"],
            _features_text(row),
            ", ".join(_num(g) for g in row["gains"]) or "-",
            _params_text(row),
        ]
        for row in rows
    ]
    header = ["preset", "law", "features", "gains", "law parameters"]
    print_table("controller presets (gains: Table 12)", header, cells, whole=2)
    say("npmdm presets NAME: one preset, gain by feature")
