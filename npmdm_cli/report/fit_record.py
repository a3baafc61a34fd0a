"""What a machine model was fitted on, as ``reproduce --model`` and its report say it.

``models/<model>/fit.json`` (:func:`npmdm_cli.thesis.calibrated.write_fit_record`) keeps the
model's training entries, one per experiment of its calibration, in the overlay's words:
``"sine_sweep: Tables 4, 5 (pi_sfc, old_mrac_machine)"`` (the published cells of those
tables and columns were fitted), and ``looked_at_tables``, the tables of the
cross-validation folds its structure was chosen on. An ensemble has no record of its own:
its members' (``bands.json`` names them) stand for it, since its value is computed from
theirs.

A verdict under a model on cells the model was fitted on is a fit, not a prediction:
:func:`in_sample_mark` says so beside every verdict line that names those tables.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["fit_records", "fitted_cells", "fitted_text", "in_sample_mark", "table_list"]

#: What a verdict says when the model has no record of its training cells.
UNRECORDED = "(in-sample: the model was fitted on the catalogue's published cells)"


def table_list(tables) -> str:
    """Table numbers as the thesis's pairs and runs read: "4-9", "8/9", "2, 13, fig60".

    Examples
    --------
    >>> table_list([4, 5, 6, 7, 8, 9]), table_list(["8", "9"]), table_list([2, 13, "fig60"])
    ('4-9', '8/9', '2, 13, fig60')
    """
    parts: list[list[str]] = []
    for t in (str(t) for t in tables):
        last = parts[-1][-1] if parts else ""
        if t.isdigit() and last.isdigit() and int(t) == int(last) + 1:
            parts[-1].append(t)
        else:
            parts.append([t])
    sep = {1: "", 2: "/"}
    return ", ".join(p[0] + sep.get(len(p), "-") + p[-1] if len(p) > 1 else p[0] for p in parts)


def fit_records(models_dir: Path, model: str) -> list[dict]:
    """The fit records of ``model`` under ``models_dir`` (``results/<root>/models``): its
    ``fit.json``, or an ensemble's members' (empty if none is recorded)."""
    d = Path(models_dir)
    own = d / model / "fit.json"
    if own.is_file():
        return [json.loads(own.read_text())]
    bands = d / model / "bands.json"
    members = json.loads(bands.read_text()).get("members", []) if bands.is_file() else []
    paths = [d / m / "fit.json" for m in members]
    return [json.loads(p.read_text()) for p in paths if p.is_file()]


def _entry(text: str) -> tuple[str, list[str], list[str]]:
    """``(experiment, tables, controllers)`` of a training entry (see the module)."""
    head, _, rest = str(text).partition(" (")
    experiment, _, tables = head.partition(": ")
    tables = [t.strip() for t in tables.removeprefix("Tables ").split(",") if t.strip()]
    ctrls = [c.strip() for c in rest.rstrip(")").split(",") if c.strip()]
    return experiment.strip(), tables, ctrls


def fitted_cells(records: list[dict]) -> set[tuple[str, str, str]]:
    """``(experiment, table, controller)`` of every published cell the records fitted.

    Examples
    --------
    >>> sorted(fitted_cells([{"training": ["e: Tables 8, 9 (pi_sfc)"]}]))
    [('e', '8', 'pi_sfc'), ('e', '9', 'pi_sfc')]
    """
    out = set()
    for rec in records:
        for text in rec.get("training") or []:
            experiment, tables, ctrls = _entry(text)
            out |= {(experiment, t, c) for t in tables for c in ctrls}
    return out


def fitted_text(records: list[dict]) -> str:
    """The published cells the records fitted, per table: "Tables 4, 5 (pi_sfc,
    old_mrac_machine); Tables 14, 15 (new_mrac)"; empty without a training entry."""
    by: dict[str, list[str]] = {}
    for rec in records:
        for text in rec.get("training") or []:
            _, tables, ctrls = _entry(text)
            for t in tables:
                by.setdefault(t, [])
                by[t] += [c for c in ctrls if c not in by[t]]
    groups: list[tuple[list[str], list[str]]] = []
    for t, ctrls in sorted(by.items(), key=lambda kv: (not kv[0].isdigit(), kv[0].zfill(4))):
        if groups and groups[-1][1] == ctrls:
            groups[-1][0].append(t)
        else:
            groups.append(([t], ctrls))
    return "; ".join(f"Tables {table_list(ts)} ({', '.join(cs)})" for ts, cs in groups)


def in_sample_mark(records: list[dict] | None, cells, tables) -> str:
    """The in-sample mark of a verdict under a model on ``tables`` (" (in-sample: ...)", or
    "" when none of their cells was fitted or looked at).

    ``cells`` is the model's comparison (``experiment``, ``table``, ``controller`` per
    published cell); ``records`` :func:`fit_records` (None or empty: the model's training
    cells are not recorded, so it is said to be fitted on the catalogue's cells).

    Examples
    --------
    >>> import pandas as pd
    >>> cells = pd.DataFrame({"experiment": ["e", "e"], "table": [8, 8],
    ...                       "controller": ["pi_sfc", "dfmrac"]})
    >>> in_sample_mark([{"training": ["e: Tables 8 (pi_sfc, dfmrac)"]}], cells, [8])
    ' (in-sample: the model was fitted on these cells)'
    >>> in_sample_mark([{"training": ["e: Tables 8 (pi_sfc)"]}], cells, [8])
    ' (partly in-sample: the model was fitted on 1 of these 2 cells)'
    """
    tables = [str(t) for t in tables]
    if not tables:
        return ""
    if not records:
        return f" {UNRECORDED}"
    fitted = fitted_cells(records)
    sel = cells[cells["table"].astype(str).isin(tables)]
    keys = list(zip(sel["experiment"], sel["table"].astype(str), sel["controller"], strict=True))
    n_fit = sum(k in fitted for k in keys)
    if keys and n_fit == len(keys):
        return " (in-sample: the model was fitted on these cells)"
    if n_fit:
        return f" (partly in-sample: the model was fitted on {n_fit} of these {len(keys)} cells)"
    looked = {str(t) for rec in records for t in rec.get("looked_at_tables") or []}
    seen = [t for t in tables if t in looked]
    if seen:
        return f" (its structure was chosen after looking at Tables {table_list(seen)})"
    return ""
