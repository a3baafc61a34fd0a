"""Which experiments a verdict may judge: only those run as the catalogue gives them.

A published table is held against the experiment that reproduces its set-up (the
catalogue of ``npmdm reproduce``, the thesis's durations, windows and parameters). A run of
the same experiment with ``--set`` overrides, a machine model's overlay, or a config that
no longer resolves to the catalogue's (a shorter duration, another metric window) is
still reported on its own page, but the verdict and the claims leave it out and say why in
one line: ``not judged: table02_sine_sim ran with --set duration_s=0.5``.

An experiment is judged when its manifest records no override, the nominal model, and,
given the catalogue's folder, its resolved config equals the catalogue's (the
``description`` aside); an experiment that is not in the catalogue is then not judged
either (its set-up is not one the thesis published).

The runs of ``npmdm reproduce --model M`` (``models/M/``) are judged under that model: the
caller names the model it expects, and an experiment is then judged when its manifest
records that model, no override beyond the model's own (:func:`model_sets`, the model's
values put in as ``--set``) and, given the catalogue, the catalogue's config with the
model's values. A run under any other model, with a tuned controller or with a ``--set`` of
its own stays out, as under the nominal model.

A verdict under a model on the cells the model was fitted on is a fit, not a prediction:
:func:`in_sample_mark` says so beside it. ``models/<model>/fit.json``
(:func:`npmdm_cli.thesis.calibrated.write_fit_record`) keeps the model's training entries,
one per experiment of its calibration, in the overlay's words: ``"sine_sweep: Tables 4, 5
(pi_sfc, old_mrac_machine)"`` (the published cells of those tables and columns were
fitted), and ``looked_at_tables``, the tables its structure was chosen after looking at
(those of the cross-validation folds it names and the overlay's own
``fitted_on.looked_at_tables``: machine_h3's H3 was formed on Table 9). An ensemble has no record of its own: its members' (``bands.json`` names
them) stand for it, since its value is computed from theirs.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

from npmdm_cli.config.errors import ConfigError, short_repr
from npmdm_cli.published.evaluation import evaluated_tables

__all__ = [
    "catalogue_reference",
    "config_differences",
    "fit_records",
    "fitted_cells",
    "fitted_text",
    "in_sample_mark",
    "model_sets",
    "not_judged",
    "table_list",
]

#: Resolved-config fields that change no result (left out of the comparison).
IGNORED_FIELDS: frozenset[str] = frozenset({"description"})

#: At most this many differing fields are named in a reason.
MAX_NAMED = 3


def _flatten(value, prefix: str = "") -> dict[str, object]:
    """A nested mapping as dotted keys -> leaves; a list of mappings by index (a
    controller's entry), a list of numbers is one leaf (a gain vector)."""
    if isinstance(value, list) and any(isinstance(v, dict) for v in value):
        value = {str(i): v for i, v in enumerate(value)}
    if not isinstance(value, dict):
        return {prefix: value}
    out: dict[str, object] = {}
    for k, v in value.items():
        out.update(_flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


def config_differences(resolved: dict, reference: dict) -> list[str]:
    """``key=value`` of each field of ``resolved`` that differs from ``reference``.

    Examples
    --------
    >>> config_differences({"duration_s": 0.5, "plant": {"k": 1}}, {"duration_s": 4.0,
    ...     "plant": {"k": 1}})
    ['duration_s=0.5']
    """
    mine, theirs = _flatten(resolved), _flatten(reference)
    out = []
    for key in sorted(set(mine) | set(theirs)):
        if key.split(".", 1)[0] in IGNORED_FIELDS:
            continue
        if mine.get(key, "<unset>") != theirs.get(key, "<unset>"):
            out.append(f"{key}={short_repr(mine.get(key, '<unset>'))}")
    return out


@functools.lru_cache(maxsize=64)
def _reference(path: Path, mtime_ns: int, sets: tuple[str, ...] = ()) -> dict | None:
    # late: the report reads a catalogue config only when it has one to compare
    from pydantic import ValidationError

    from npmdm_cli.config.overrides import apply_override, parse_set_option
    from npmdm_cli.config.schema import ExperimentConfig
    from npmdm_cli.config.yaml import load_yaml
    from npmdm_cli.study.experiment import resolved_config  # what a manifest records

    try:
        raw, _ = load_yaml(path)
        for item in sets:
            apply_override(raw, *parse_set_option(item))
        return resolved_config(ExperimentConfig.model_validate(raw))
    except (OSError, ValueError, ValidationError, ConfigError):
        return None


def catalogue_reference(
    catalogue: Path | None, experiment: str, sets: list[str] | None = None
) -> dict | None | bool:
    """The catalogue's resolved config of ``experiment`` (with the ``--set`` items ``sets``,
    a model's values, applied).

    Returns None when no catalogue is given (nothing to compare), False when the
    catalogue has no such experiment, else the resolved config, as ``run`` records it
    (:func:`npmdm_cli.study.experiment.resolved_config`).
    """
    if catalogue is None:
        return None
    path = Path(catalogue) / f"{experiment}.yaml"
    if not path.is_file():
        return False
    ref = _reference(path.resolve(), path.stat().st_mtime_ns, tuple(sets or ()))
    return False if ref is None else ref


def model_sets(model: dict, experiment: str) -> list[str]:
    """The ``--set KEY=VALUE`` items a machine model puts into ``experiment``.

    ``model`` is the model as a manifest records it (``plant``, ``implementation`` and
    ``only``, :func:`npmdm_cli.calibration.registry.model_record`). The items are those of
    :func:`npmdm_cli.calibration.output.overlay_sets`: a key with ``only`` applies only in
    the experiments listed, a tagged key ``PATH@TAG`` (always with ``only``) sets ``PATH``
    there in place of the plain key (:func:`npmdm_cli.config.overrides.scoped_values`), and
    each value is written as its ``repr``.

    Examples
    --------
    >>> m = {"plant": {"a": 1.0, "b@x": 2.0}, "implementation": {}, "only": {"b@x": ["e"]}}
    >>> model_sets(m, "e"), model_sets(m, "f")
    (['a=1.0', 'b=2.0'], ['a=1.0'])
    """
    from npmdm_cli.config.overrides import scoped_values  # late: pydantic, as _reference

    values = {**(model.get("plant") or {}), **(model.get("implementation") or {})}
    scoped = scoped_values(values, model.get("only") or {}, experiment)
    return [f"{k}={v!r}" for k, v in scoped.items()]


def not_judged(
    manifest: dict, catalogue: Path | None = None, expected_model: str | None = None
) -> str | None:
    """Why the experiment of ``manifest`` stays out of the verdict, or None if it is judged.

    Parameters
    ----------
    manifest : dict
        The experiment's ``manifest.json``.
    catalogue : pathlib.Path, optional
        The folder of the catalogue configs; given, the manifest's resolved config must
        equal the catalogue's (with the expected model's values) and an experiment not in
        it is not judged.
    expected_model : str, optional
        The model the verdict is under (``reproduce --model M`` judges ``models/M/`` under
        ``M``); default the nominal one. The model's own overrides (:func:`model_sets`) are
        then no ``--set`` of the run's.

    Examples
    --------
    >>> not_judged({"experiment": "table02_sine_sim", "overrides": ["duration_s=0.5"]})
    'table02_sine_sim ran with --set duration_s=0.5'
    >>> not_judged({"experiment": "table02_sine_sim", "overrides": []}) is None
    True
    >>> m = {"experiment": "t", "overrides": ["a=1.0"], "model": {"name": "m", "plant": {"a": 1.0}}}
    >>> not_judged(m), not_judged(m, expected_model="m")
    ('t ran under the machine model m', None)
    """
    name = str(manifest.get("experiment", "?"))
    model = manifest.get("model")
    model = model if isinstance(model, dict) else {}
    model_name = str(model.get("name", "nominal"))
    expected = expected_model or "nominal"
    if model_name != expected:
        ran = "the nominal model" if model_name == "nominal" else f"the machine model {model_name}"
        return f"{name} ran under {ran}" + ("" if expected == "nominal" else f", not {expected}")
    tuned = manifest.get("controller_overlay")
    if tuned:
        return f"{name} ran with the tuned controller {tuned} (--controller-overlay)"
    own = model_sets(model, name) if model else []
    sets = [str(s) for s in manifest.get("overrides") or [] if str(s) not in own]
    if sets:
        return f"{name} ran with " + " ".join(f"--set {s}" for s in sets)
    ref = catalogue_reference(catalogue, name, own)
    if ref is False:
        return f"{name} is not a catalogue experiment (`npmdm reproduce` runs those)"
    resolved = manifest.get("resolved_config")
    if isinstance(ref, dict) and isinstance(resolved, dict):
        diff = config_differences(resolved, ref)
        if diff:
            more = len(diff) - MAX_NAMED
            named = ", ".join(diff[:MAX_NAMED]) + (f" and {more} more" if more > 0 else "")
            return f"{name} ran with a config that differs from the catalogue's: {named}"
    return None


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
    """The published cells the records fitted, tables with the same columns together:
    "Tables 4-9 (pi_sfc, old_mrac_machine); Table 13 (mrac_un)"; empty without a training
    entry (``npmdm models`` and the report both describe a fit by it).

    Examples
    --------
    >>> fitted_text([{"training": ["a: Tables 4, 5 (pi_sfc)", "b: Tables 13, fig60 (mrac_un)"]}])
    'Tables 4/5 (pi_sfc); Table 13, Figure 60 (mrac_un)'
    """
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
    return "; ".join(f"{_tables_word(ts)} ({', '.join(cs)})" for ts, cs in groups)


def _tables_word(tables: list[str]) -> str:
    """``Table 13``, ``Tables 4-9``; a figure's cells (``fig60``) as ``Figure 60``."""
    nums = [t for t in tables if not t.startswith("fig")]
    figs = [t.removeprefix("fig") for t in tables if t.startswith("fig")]
    parts = [f"{'Table' if len(nums) == 1 else 'Tables'} {table_list(nums)}"] if nums else []
    if figs:
        parts.append(f"{'Figure' if len(figs) == 1 else 'Figures'} {', '.join(figs)}")
    return ", ".join(parts)


def in_sample_mark(records: list[dict] | None, cells, tables, what: str = "cells") -> str:
    """The in-sample mark of a verdict under a model on ``tables`` (" (in-sample: ...)", or
    "" when none of their cells was fitted or looked at); ``what`` names the cells. A fit
    record names tables and columns, not rows: a cell counts as fitted when its column was
    (the fit used some of the column's rows), and the mark says so. A table
    the model's structure was chosen after looking at is named whether or not cells of it
    were fitted.

    ``cells`` is the model's comparison (``experiment``, ``table``, ``controller`` per
    published cell); ``records`` :func:`fit_records` (None or empty: the model's training
    cells are not recorded, so it is said to be fitted on the catalogue's cells).

    Examples
    --------
    >>> import pandas as pd
    >>> cells = pd.DataFrame({"experiment": ["e", "e"], "table": [8, 8],
    ...                       "controller": ["pi_sfc", "dfmrac"]})
    >>> in_sample_mark([{"training": ["e: Tables 8 (pi_sfc, dfmrac)"]}], cells, [8])
    ' (in-sample: the model was fitted on the columns of these cells (some rows))'
    >>> in_sample_mark([{"training": ["e: Tables 8 (pi_sfc)"]}], cells, [8])
    ' (partly in-sample: 1 of these 2 cells lie in columns the model was fitted on (some rows))'
    >>> in_sample_mark([{"training": ["e: Tables 8 (pi_sfc)"], "looked_at_tables": ["8"]}],
    ...                cells, [8])[-57:]
    'rows); its structure was chosen after looking at Table 8)'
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
    parts = []
    # the record names tables and columns, the fit used some rows of each
    if keys and n_fit == len(keys):
        parts.append(f"in-sample: the model was fitted on the columns of these {what} (some rows)")
    elif n_fit:
        parts.append(
            f"partly in-sample: {n_fit} of these {len(keys)} {what} lie in columns the model "
            "was fitted on (some rows)"
        )
    looked = {str(t) for rec in records for t in rec.get("looked_at_tables") or []}
    seen = [t for t in tables if t in looked]
    if seen:
        parts.append(looked_at_text(seen))
    return f" ({'; '.join(parts)})" if parts else ""


def claims_mark(models_dir: Path, model: str, claims, cells) -> str:
    """The in-sample mark of ``model``'s claims count (:func:`in_sample_mark` over the tables
    its evaluated claims read, from the ``holds_<model>`` column of ``claims``); "" for the
    nominal simulation. The CLI's line and the report's caption both carry it."""
    if model == "nominal":
        return ""
    tables = evaluated_tables(claims, f"holds_{model}")
    return in_sample_mark(fit_records(models_dir, model), cells, tables, "cells of their tables")


def looked_at_text(tables: list[str]) -> str:
    """``its structure was chosen after looking at Tables 4/5, 8/9``: what no score on those
    tables can claim (the in-sample mark, ``npmdm models``' hold-out column)."""
    return f"its structure was chosen after looking at {_tables_word([str(t) for t in tables])}"
