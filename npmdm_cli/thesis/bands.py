"""Prediction bands of an ensemble model: what ``run`` and ``reproduce --model`` write.

The band arithmetic (low = min, central = geometric mean, high = max of the members'
values per published cell; coverage and median width per group of cells) is
:mod:`npmdm_cli.published.bands`; this module writes ``band.csv`` and ``bands.json``
(:func:`write_bands`), for the catalogue or for one experiment (:func:`experiment_bands`).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from npmdm_cli.published.bands import (
    CELL,
    CONFORMAL_GROUPS,
    LEAVE_ONE_FOLD_OUT,
    POOLED,
    band_frame,
    conformal_frame,
    coverage,
)
from npmdm_cli.published.compare import compare, parse_tables
from npmdm_cli.report.tables import load_results


def write_bands(out_dir: Path, wide: pd.DataFrame, members: list[str], record: dict) -> dict:
    """Write ``band.csv`` and ``bands.json`` (the ensemble's record, how the band is made,
    and :func:`coverage`) in ``out_dir``; returns the coverage."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    bands = band_frame(wide, members)
    bands.to_csv(out_dir / "band.csv", index=False, float_format="%.6g")
    stats = coverage(bands)
    doc = {
        "ensemble": record,
        "members": members,
        "band": "low = min, high = max, central = geometric mean of the members' values",
        "coverage": "share of published cells with low <= published <= high",
        "width": "high / low",
        "groups": stats,
    }
    (out_dir / "bands.json").write_text(json.dumps(doc, indent=2) + "\n")
    return stats


def _published_cells(results_dir: Path) -> pd.DataFrame | None:
    """One results folder's published cells with its simulated values (``runs.csv``,
    ``manifest.json``); None when the experiment names no thesis table."""
    runs, manifest = load_results(results_dir)
    tables = parse_tables(manifest.get("table"))
    if not tables or "preset" not in runs.columns:
        return None
    f = compare(runs, tables, list(manifest.get("sweep_keys", [])))
    return f.assign(experiment=str(manifest.get("experiment", Path(results_dir).name)))


def experiment_bands(member_dirs: dict[str, Path], out_dir: Path, record: dict) -> dict | None:
    """``npmdm run CONFIG --model ENSEMBLE``: the band of one experiment from its members'
    results folders (``runs.csv`` and ``manifest.json``), in ``out_dir``'s ``band.csv``
    and ``bands.json``; None (nothing written) when the experiment names no thesis table."""
    wide = None
    for label, d in member_dirs.items():
        f = _published_cells(d)
        if f is None:
            return None
        f = f.drop_duplicates(CELL)
        if wide is None:
            wide = f[[c for c in [*CELL, "row_value", "published"] if c in f.columns]]
        sim = f[[*CELL, "simulated"]].rename(columns={"simulated": f"simulated_{label}"})
        wide = wide.merge(sim, on=CELL, how="left")
    return write_bands(out_dir, wide, list(member_dirs), record)


def experiment_conformal_bands(results_dir: Path, band: dict, record: dict) -> dict | None:
    """``npmdm run CONFIG --model MODEL`` with a cross-validated model: its conformal band
    (:func:`write_conformal_bands`) of the experiment's published cells, in the results
    folder; None (nothing written) when the experiment names no thesis table."""
    f = _published_cells(results_dir)
    return None if f is None else write_conformal_bands(results_dir, f, band, record)


def write_conformal_bands(out_dir: Path, cells: pd.DataFrame, band: dict, record: dict) -> dict:
    """``band.csv`` and ``bands.json`` of one cross-validated model (``reproduce --model``):
    every cell ``simulated ×/÷ 10**q`` with the half-widths ``band`` carries
    (:func:`npmdm_cli.calibration.folds.band_record`); returns the coverage on ``cells``.

    The model was fitted on these cells, so this coverage is in-sample; it is counted over
    the machine tables' banded columns (:data:`npmdm_cli.published.bands.CONFORMAL_GROUPS`),
    as the out-of-fold one. The half-widths
    are pooled over every scored fold and were themselves scored on no fold; what was
    scored out of fold is the leave-one-fold-out bands (``band["out_of_fold_coverage"]``,
    and per fold its half-width and coverage, ``band["per_fold"]``), written beside it.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    bands = conformal_frame(cells.drop_duplicates(CELL), band["halfwidth_log10"])
    bands.to_csv(out_dir / "band.csv", index=False, float_format="%.6g")
    stats = coverage(bands, CONFORMAL_GROUPS)
    doc = {
        "model": record,
        "kind": "conformal",
        "level": band["level"],
        "halfwidth_log10": band["halfwidth_log10"],
        "halfwidth_is": POOLED,
        "band": "simulated x/÷ 10**q, q per column group from the cross-validation's "
        "out-of-fold errors (split conformal)",
        "coverage": "share of published cells with low <= published <= high",
        "groups": stats,
        "groups_are": "in-sample: the model was fitted on every fold; overall: the machine "
        "tables' adaptive and baseline columns (the banded cells)",
        "out_of_fold": band.get("out_of_fold_coverage"),
        "out_of_fold_is": f"coverage of {LEAVE_ONE_FOLD_OUT}, not of the pooled q",
        "per_fold": band.get("per_fold"),
        "scored_folds": band.get("scored_folds"),
    }
    (out_dir / "bands.json").write_text(json.dumps(doc, indent=2) + "\n")
    return stats
