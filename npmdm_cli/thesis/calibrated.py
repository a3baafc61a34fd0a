"""``npmdm reproduce --model NAME``: the catalogue on a calibrated model, beside the nominal.

The model's overlay (a shipped model, :mod:`npmdm_cli.calibration.registry`) is applied to every catalogue config as
``--set`` overrides (a tuned controller of ``--controller-overlay`` replaces its preset in
the model's runs too, its experiment paths after the model's). Its runs go to
``results/models/NAME/<experiment>/`` (own
``reproduction.csv``, ``claims.csv``); ``results/models/comparison.csv`` holds every
published cell with one row per model (``model`` = ``nominal`` or ``NAME``) and
``results/models/claims.csv`` each claim per model. The same in wide form, for reading
side by side: ``results/models/side_by_side.csv`` (one row per published cell: published,
then simulated and ratio of each model, :func:`wide_comparison`) and
``results/models/claims_side_by_side.csv`` (one row per claim: published, then simulated and
verdict of each model, :func:`wide_claims`). The catalogue report (``report.md`` /
``report.html`` of the results folder) gets a section "Nominal and calibrated" with both
and a figure per experiment overlaying published, nominal and calibrated
(:mod:`npmdm_cli.report.model_pages`).

An ensemble model (:class:`npmdm_cli.calibration.registry.Ensemble`) runs each member
as above, under ``results/models/<member>/``, and writes ``results/models/<ensemble>/``:
``band.csv`` (per published cell the members' lowest, central = geometric mean, and highest
value, :mod:`npmdm_cli.thesis.bands`), ``bands.json`` (coverage and median band width per
group of cells) and ``reproduction.csv`` of the central value, whose verdicts are computed
as any model's; ``side_by_side.csv`` then holds the nominal, each member and the ensemble's
central value with ``low_<ensemble>`` / ``high_<ensemble>`` columns
(:func:`reproduce_ensemble`).

Note: the overlay changes the sensor settings of a config, and the noise seed derives from
them (``study.matrix``), so the model's runs see another noise realisation than the
calibration's (which pins the nominal seeds): same statistics, slightly different cells.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.calibration import protocol, registry
from npmdm_cli.calibration.output import overlay_sets
from npmdm_cli.calibration.protocol import APPENDIX_A3, CHAPTER5, NEW_COLUMNS, OLD_COLUMNS
from npmdm_cli.config.controller_overlay import (
    apply_controller_overlay,
    experiment_sets,
    read_controller_overlay,
    runs_preset,
)
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published import verdicts as V
from npmdm_cli.published.bands import band_lines, coverage_lines
from npmdm_cli.published.evaluation import claims_held
from npmdm_cli.published.judged import claims_mark, fit_records, in_sample_mark, table_list
from npmdm_cli.report.claims import left_out, write_claims
from npmdm_cli.report.pages import report_experiment
from npmdm_cli.study.experiment import build_runs, run_experiment
from npmdm_cli.thesis.bands import write_bands, write_conformal_bands
from npmdm_cli.thesis.reproduction import gather

CELL = ["experiment", "table", "row", "controller", "metric"]


def wide_comparison(long: pd.DataFrame, models: list[str]) -> pd.DataFrame:
    """One row per published cell: ``published``, ``simulated_<m>``, ``ratio_<m>`` per model.

    ``long`` has a ``model`` column (``models/comparison.csv``). A cell met by several runs
    (an extra swept key) keeps its first run, as the thesis-layout tables do.
    """
    long = long.drop_duplicates([*CELL, "model"])
    keep = [*CELL, *(["row_value"] if "row_value" in long.columns else []), "published"]
    out = long[long["model"] == models[0]][keep].reset_index(drop=True)
    for m in models:
        sub = long[long["model"] == m][[*CELL, "simulated", "ratio"]]
        sub = sub.rename(columns={"simulated": f"simulated_{m}", "ratio": f"ratio_{m}"})
        out = out.merge(sub, on=CELL, how="left")
    return out


def wide_claims(long: pd.DataFrame, models: list[str]) -> pd.DataFrame:
    """One row per claim: ``published``, ``criterion``, ``simulated_<m>``, ``holds_<m>``
    (and ``at_least_<m>``, ``note_<m>`` where ``long`` has them: why a claim was not run
    or not judged)."""
    first = long[long["model"] == models[0]]
    out = first[["claim", "source", "published", "criterion"]].reset_index(drop=True)
    extra = [c for c in ("at_least", "note") if c in long]
    for m in models:
        sub = long[long["model"] == m][["claim", "simulated", "holds", *extra]]
        out = out.merge(
            sub.rename(
                columns={
                    "simulated": f"simulated_{m}",
                    "holds": f"holds_{m}",
                    "at_least": f"at_least_{m}",
                    "note": f"note_{m}",
                }
            ),
            on="claim",
            how="left",
        )
    return out


def median_abs_log10(ratio: pd.Series) -> float:
    """Median |log10 ratio| of the finite positive ratios (NaN if there are none)."""
    r = pd.to_numeric(ratio, errors="coerce").to_numpy(dtype=float)
    r = r[np.isfinite(r) & (r > 0)]
    return float(np.median(np.abs(np.log10(r)))) if r.size else float("nan")


def side_by_side(
    results_root: Path,
    model_root: Path,
    model: str,
    members: list[str] | None = None,
    banded: bool = False,
) -> tuple[Path, Path]:
    """``models/comparison.csv`` and ``models/claims.csv`` with a ``model`` column, and
    their wide forms ``models/side_by_side.csv`` and ``models/claims_side_by_side.csv``.

    An ensemble ``model`` has ``members`` (their runs under ``models/<member>/``): each
    member's columns come before the ensemble's (its central value), and the wide form
    adds the band as ``low_<model>`` and ``high_<model>`` (``models/<model>/band.csv``), as
    it does for a ``banded`` single model (a cross-validated model's conformal band).
    """
    out = model_root.parent
    labelled = [("nominal", Path(results_root))]
    labelled += [(m, out / m) for m in members or []] + [(model, model_root)]
    comps, claims = [], []
    for label, root in labelled:
        for frames, name in ((comps, "reproduction.csv"), (claims, "claims.csv")):
            path = root / name
            if path.exists() and path.stat().st_size:
                f = pd.read_csv(path, dtype={"row": str})
                f.insert(0, "model", label)
                frames.append(f)
    comp_path, claims_path = out / "comparison.csv", out / "claims.csv"
    models = [label for label, _ in labelled]
    if comps:
        long = pd.concat(comps, ignore_index=True)
        long.to_csv(comp_path, index=False, float_format="%.6g")
        wide = wide_comparison(long, models)
        band_csv = model_root / "band.csv"
        if (members or banded) and band_csv.is_file():
            b = pd.read_csv(band_csv, dtype={"row": str})[[*CELL, "low", "high"]]
            wide = wide.merge(
                b.rename(columns={"low": f"low_{model}", "high": f"high_{model}"}),
                on=CELL,
                how="left",
            )
        wide.to_csv(out / "side_by_side.csv", index=False, float_format="%.6g")
    if claims:
        long = pd.concat(claims, ignore_index=True)
        long.to_csv(claims_path, index=False)
        have = [m for m in models if m in set(long["model"])]
        wide_claims(long, have).to_csv(out / "claims_side_by_side.csv", index=False)
    return comp_path, claims_path


#: Groups of the machine's published cells (protocol ``machine``), reported apart: the
#: baseline (training) columns, the adaptive (hold-out) columns of Tables 4-7 and of
#: Tables 8/9 (hypothesis H3 was formed after looking at Table 9's DFMRAC cells, so Tables
#: 8/9 are not a clean test of it), and the appendix Tables 14-19.
MACHINE_GROUPS: tuple[tuple[str, tuple[int, ...], tuple[str, ...] | None], ...] = (
    ("baseline columns, Tables 4-9", CHAPTER5, OLD_COLUMNS),
    ("adaptive columns, Tables 4-7", (4, 5, 6, 7), NEW_COLUMNS),
    ("adaptive columns, Tables 8/9", (8, 9), NEW_COLUMNS),
    ("Tables 14-19", APPENDIX_A3, None),
)


def group_label(name: str, tables: tuple[int, ...], ran: list[int]) -> str:
    """The group's name with the tables that ran in place of its own, when a partial
    reproduction (``--only``) ran fewer.

    Examples
    --------
    >>> group_label("baseline columns, Tables 4-9", (4, 5, 6, 7, 8, 9), [8, 9])
    'baseline columns, Tables 8/9'
    """
    if not ran or set(ran) == set(tables):
        return name
    head = name.rpartition("Tables ")[0]
    return f"{head}Table{'s' if len(ran) > 1 else ''} {table_list(ran)}"


def group_errors(wide: pd.DataFrame, ratio_column: str) -> pd.DataFrame:
    """Per :data:`MACHINE_GROUPS` group: cells, median and worst |log10| of ``ratio_column``,
    and the share of the cells within x1.5.

    ``wide`` is ``models/side_by_side.csv`` (one row per published cell); ``label`` is the
    group's name with the tables of ``wide`` it holds (:func:`group_label`).
    """
    table = pd.to_numeric(wide["table"], errors="coerce")
    rows = []
    for name, tables, ctrls in MACHINE_GROUPS:
        sel = table.isin(tables)
        if ctrls is not None:
            sel &= wide["controller"].isin(ctrls)
        r = pd.to_numeric(wide.loc[sel, ratio_column], errors="coerce").to_numpy(dtype=float)
        a = np.abs(np.log10(r[np.isfinite(r) & (r > 0)]))
        ran = sorted({int(t) for t in table[sel].dropna()})
        rows.append(
            {
                "group": name,
                "label": group_label(name, tables, ran),
                "n": int(sel.sum()),
                "median_abs_log10": float(np.median(a)) if a.size else float("nan"),
                "worst_abs_log10": float(np.max(a)) if a.size else float("nan"),
                "within_x1.5": float(V.within(r, 1.5).sum() / a.size) if a.size else float("nan"),
            }
        )
    return pd.DataFrame(rows)


def summary_lines(out: Path, model: str) -> list[str]:
    """Per thesis table the verdict of each model (fractions beside the median), the tables
    reproduced under each and under neither, the groups of cells, and the claims."""
    lines, wide = [], None
    wide_path, claims_path = out / "side_by_side.csv", out / "claims_side_by_side.csv"
    if wide_path.is_file():
        wide = pd.read_csv(wide_path, dtype={"row": str})
        lines.append(f"  verdict bars: {V.bars_text()}")
        for m in ("nominal", model):
            lines.append(f"  {m}:")
            long = wide.assign(ratio=wide[f"ratio_{m}"])
            lines += [f"  {line}" for line in V.summary_lines(long)]
        ov = V.overview(
            V.table_level(V.table_verdicts(wide.assign(ratio=wide["ratio_nominal"]))),
            V.table_level(V.table_verdicts(wide.assign(ratio=wide[f"ratio_{model}"]))),
        )
        names = {"nominal": "the nominal simulation", "model": model}
        records = fit_records(out, model)
        for k in ("nominal", "model"):
            mark = in_sample_mark(records, wide, ov[k]) if k == "model" else ""
            lines.append(f"  reproduced under {names[k]}: Tables {_tables(ov[k])}{mark}")
        lines.append(
            f"  reproduced under neither: Tables {_tables(sorted(ov['partly'] + ov['neither']))}"
        )
        lines.append(f"  {'group':<30} {'cells':>5}  median / worst |log10|: nominal  {model}")
        nom, mod = group_errors(wide, "ratio_nominal"), group_errors(wide, f"ratio_{model}")
        for (_, a), (_, b) in zip(nom.iterrows(), mod.iterrows(), strict=True):
            if a["n"] == 0:
                continue  # a group this (partial) reproduction did not run
            lines.append(
                f"  {a['label']:<30} {a['n']:>5}  {a['median_abs_log10']:.3f} / "
                f"{a['worst_abs_log10']:.3f} ({V.percent(a['within_x1.5'])} within x1.5)  "
                f"{b['median_abs_log10']:.3f} / {b['worst_abs_log10']:.3f} "
                f"({V.percent(b['within_x1.5'])} within x1.5)"
            )
    if claims_path.is_file():
        claims = pd.read_csv(claims_path)
        # an ensemble has no claims of its own (they need traces): its members' are shown
        for m in [c.removeprefix("holds_") for c in claims.columns if c.startswith("holds_")]:
            held, run = claims_held(claims, f"holds_{m}")
            line = f"  claims holding (two-sided), {m}: {held} of {run} evaluated"
            if f"at_least_{m}" in claims.columns:
                old, _ = claims_held(claims, f"at_least_{m}")
                line += f" (one-sided 'at least': {old})"
            if wide is not None:  # the claims' tables under the model
                line += claims_mark(out, m, claims, wide)
            lines.append(line)
    return lines


def _tables(tables: list[int]) -> str:
    return ", ".join(str(t) for t in tables) if tables else "none"


def _run_model(
    overlay: Path,
    ov,
    paths: list[Path],
    root: Path,
    jobs: int,
    echo: Callable[[str], None],
    controller_overlay: Path | None = None,
) -> int:
    """Run ``paths`` with one overlay into ``root`` (its ``reproduction.csv``,
    ``claims.csv`` and ``fit.json``); returns the number of failed runs.

    A ``controller_overlay`` replaces its preset in the experiments that run it, and its
    experiment paths win over the model's settings, as ``npmdm tune`` (which tuned them on
    top of the model) and ``npmdm run --model M --controller-overlay F`` have them. The
    runs are judged under the model (:func:`npmdm_cli.published.judged.not_judged` with
    ``expected_model``): an experiment run otherwise (a tuned controller) is left out of
    ``reproduction.csv`` and the claims, with a ``not judged:`` line.
    """
    record = registry.model_record(overlay, ov)
    ctrl = None if controller_overlay is None else read_controller_overlay(controller_overlay)
    names, failed = [], 0
    for path in paths:
        sets = overlay_sets(overlay, Path(path).stem)  # keys fitted with `only:` stay scoped
        loaded, tuned = None, None  # a tuned experiment's manifest names it (not judged)
        if ctrl is not None:
            loaded = load_yaml(path)
            if runs_preset(loaded[0], ctrl.preset()):
                apply_controller_overlay(loaded[0], ctrl, controller_overlay)
                sets, tuned = sets + experiment_sets(ctrl), ctrl.name
        raw, base, runs, name = build_runs(path, sets, loaded=loaded)
        for line in registry.setup_warnings(ov, Path(path).stem, registry.setup_of(base, raw)):
            echo(line)
        _, manifest = run_experiment(path, runs, raw, base, name, root / name, jobs=jobs,
                                     sets=sets, model=record, controller_overlay=tuned)  # fmt: skip
        report_experiment(root / name)
        failed += manifest["n_failed"]
        names.append(name)
        echo(f"{root.name}/{name}: {len(runs)} runs ({manifest['n_failed']} failed)")
    left = left_out(root, [root / n for n in names], expected_model=ov.name)
    for why in left.values():
        echo(f"not judged: {why}")
    judged = [n for n in names if n not in left]
    gather(root, judged).to_csv(root / "reproduction.csv", index=False, float_format="%.6g")
    write_claims(root, ov.name)
    write_fit_record(root, ov)
    return failed


def write_fit_record(root: Path, ov) -> None:
    """``models/<model>/fit.json``: what the model was fitted on, the tables its structure
    was chosen after looking at (``looked_at_tables``: the overlay's own and those of the
    cross-validation folds it names) and its cross-validated scores, so that the report can
    say which cells are a fit and which a prediction (:mod:`npmdm_cli.published.judged`)."""
    cv = ov.scores.get("cross_validated") or {}
    looked = [str(t) for f in cv.get("looked_at") or [] for t in protocol.FOLDS.get(f, ())]
    looked += [str(t) for t in ov.fitted_on.looked_at_tables]
    doc = {
        "name": ov.name,
        "status": ov.status,
        "training": list(ov.fitted_on.training),
        "looked_at_tables": sorted(set(looked), key=lambda t: (not t.isdigit(), t.zfill(4))),
        "protocol": ov.fitted_on.protocol,
        "cross_validated": {
            k: cv[k]
            for k in ("scored_folds", "looked_at", "adaptive", "high_motion_adaptive", "baseline")
            if k in cv
        },
    }
    root.mkdir(parents=True, exist_ok=True)
    (root / "fit.json").write_text(json.dumps(doc, indent=2) + "\n")


def reproduce_model(
    model: str,
    paths: list[Path],
    configs_dir: Path,
    results_root: Path,
    *,
    jobs: int = 1,
    echo: Callable[[str], None] = print,
    controller_overlay: Path | None = None,
) -> int:
    """Run ``paths`` with the model's overlay (or with each member of an ensemble,
    :func:`reproduce_ensemble`), and a tuned ``controller_overlay`` if given (see
    :func:`_run_model`); returns the number of failed runs."""
    ensemble = registry.load_ensemble(model, configs_dir)
    if ensemble is not None:
        return reproduce_ensemble(
            *ensemble, paths, results_root, jobs=jobs, echo=echo,
            controller_overlay=controller_overlay,
        )  # fmt: skip
    overlay, ov = registry.load(model, configs_dir)
    root = Path(results_root) / "models" / overlay.stem
    failed = _run_model(overlay, ov, paths, root, jobs, echo, controller_overlay)
    band = (ov.scores.get("cross_validated") or {}).get("band")
    for stale in ("band.csv", "bands.json"):
        (root / stale).unlink(missing_ok=True)
    stats = None
    if band:
        rep = pd.read_csv(root / "reproduction.csv", dtype={"row": str})
        stats = write_conformal_bands(root, rep, band, registry.model_record(overlay, ov))
    comp, claims = side_by_side(Path(results_root), root, overlay.stem, banded=bool(band))
    for line in summary_lines(comp.parent, overlay.stem):
        echo(line)
    if stats is not None:
        for line in band_lines(band):  # pooled q; leave-one-fold-out coverage, per fold
            echo(f"  {line}")
        for line in coverage_lines(stats, "in-sample (banded machine cells)"):
            echo(line)
    echo(
        f"-> {comp.parent / 'side_by_side.csv'}, {comp.parent / 'claims_side_by_side.csv'} "
        f"(nominal and {overlay.stem} side by side; long form {comp.name}, {claims.name})"
    )
    return failed


def central_reproduction(member_root: Path, bands: pd.DataFrame) -> pd.DataFrame:
    """The ensemble's ``reproduction.csv``: a member's cells with ``simulated`` = the
    band's central value and ``ratio`` = central / published (so that its verdicts are
    computed as any model's)."""
    rep = pd.read_csv(member_root / "reproduction.csv", dtype={"row": str})
    rep = rep.drop_duplicates(CELL).drop(columns=["simulated", "ratio"])
    rep = rep.merge(bands[[*CELL, "central"]], on=CELL, how="left")
    rep = rep.rename(columns={"central": "simulated"})
    with np.errstate(divide="ignore", invalid="ignore"):
        rep["ratio"] = rep["simulated"] / rep["published"]
    cols = list(pd.read_csv(member_root / "reproduction.csv", nrows=0).columns)
    return rep[cols]


def reproduce_ensemble(
    path: Path,
    ens,
    members: list,
    paths: list[Path],
    results_root: Path,
    *,
    jobs: int = 1,
    echo: Callable[[str], None] = print,
    controller_overlay: Path | None = None,
) -> int:
    """Run ``paths`` with every member of an ensemble, each under ``models/<member>/``;
    write the band (:func:`npmdm_cli.thesis.bands.write_bands`) and the central value's
    reproduction under ``models/<ensemble>/``; print verdicts and coverage.

    Returns the number of failed runs of all members.
    """
    models_dir = Path(results_root) / "models"
    labels = [label for label, _, _ in members]
    echo(f"ensemble {ens.name}: members {', '.join(labels)} ({ens.rule})")
    failed = sum(
        _run_model(file, ov, paths, models_dir / label, jobs, echo, controller_overlay)
        for label, file, ov in members
    )
    long = []
    for label in labels:
        f = pd.read_csv(models_dir / label / "reproduction.csv", dtype={"row": str})
        long.append(f.assign(model=label))
    wide = wide_comparison(pd.concat(long, ignore_index=True), labels)
    root = models_dir / path.stem
    stats = write_bands(root, wide, labels, registry.ensemble_record(path, ens, members))
    bands = pd.read_csv(root / "band.csv", dtype={"row": str})
    central_reproduction(models_dir / labels[0], bands).to_csv(
        root / "reproduction.csv", index=False, float_format="%.6g"
    )
    comp, claims = side_by_side(Path(results_root), root, path.stem, labels)
    echo(f"  {path.stem}: the central value (geometric mean of {', '.join(labels)})")
    for line in summary_lines(comp.parent, path.stem):
        echo(line)
    for line in coverage_lines(stats):
        echo(line)
    echo(
        f"-> {root / 'band.csv'}, {root / 'bands.json'}, {comp.parent / 'side_by_side.csv'} "
        f"(nominal, {', '.join(labels)} and {path.stem} with low_/high_ columns)"
    )
    return failed
