"""``npmdm calibrate`` with ``cross_validation``: one fit per fold, each predicting its fold.

For fold ``k`` (:mod:`npmdm_cli.calibration.folds`) the calibration's experiments outside
``k`` are fitted from the config's own start (no value from another fold's fit or from an
earlier calibration), under :func:`~npmdm_cli.calibration.folds.fold_protocol`: the
objective refuses any cell of ``k`` (:class:`~npmdm_cli.calibration.protocol.ProtocolViolation`).
The fit then predicts every published cell of ``k`` (all columns), and the fold's record
(values, objective, predicted cells) goes into ``calibration.json`` under ``folds`` as soon
as it ends, so an interrupted cross-validation keeps every finished fold and the best point
of the fold it was in. Each fold's values are also written as an overlay
``RESULTS/<name>/folds/<fold>.yaml``: a parameter set of the model, e.g. for an ensemble.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration.config import CalibrationConfig
from npmdm_cli.calibration.cv_claims import claims_lines
from npmdm_cli.calibration.folds import cv_scores, fold_of, fold_protocol
from npmdm_cli.calibration.objective import Evaluation, Evaluator
from npmdm_cli.calibration.optimise import optimise
from npmdm_cli.calibration.output import cell_records, summarise
from npmdm_cli.calibration.plans import resolve_config
from npmdm_cli.calibration.protocol import PROTOCOLS
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.bands import band_lines
from npmdm_cli.published.compare import parse_tables


class FoldFailed(Exception):
    """Every point a fold evaluated failed: nothing to predict it with (exit code 1)."""


def fold_configs(cfg: CalibrationConfig, source: Path, tables: tuple) -> list[str]:
    """Experiment configs that simulate ``tables``: the protocol's hold-out experiments and
    the calibration's own experiments, as resolved paths (each once)."""
    base = Path(source).parent
    stems = [*PROTOCOLS[cfg.protocol].holdout_experiments, *(e.config for e in cfg.experiments)]
    out: list[str] = []
    for stem in stems:
        path = str(resolve_config(stem, base).resolve())
        raw, _ = load_yaml(Path(path))
        if path not in out and set(parse_tables(raw.get("table"))) & set(tables):
            out.append(path)
    return out


def fold_setup(cfg: CalibrationConfig, fold: str) -> CalibrationConfig:
    """The calibration restricted to the experiments outside ``fold``, with the
    cross-validation's per-fold starts and budget."""
    cv = cfg.cross_validation
    folds = {k: tuple(v) for k, v in cv.folds.items()}
    keep = [e for e in cfg.experiments if fold not in fold_of(e.tables, folds)]
    opt = cfg.optimiser.model_copy(
        update={
            k: v
            for k, v in (("starts", cv.starts), ("max_evaluations", cv.max_evaluations))
            if v is not None
        }
    )
    return cfg.model_copy(update={"experiments": keep, "optimiser": opt})


def run_folds(
    cfg: CalibrationConfig,
    source: Path,
    out_dir: Path,
    *,
    record: dict[str, Any],
    save: Callable[[], None],
    make_evaluator: Callable[..., Evaluator],
    progress: Callable[[str, int, Evaluation, Evaluation], None],
    only: list[str] | None = None,
    echo: Callable[[str], None] = print,
    done: Callable[[str, dict[str, Any]], None] | None = None,
) -> pd.DataFrame:
    """Fit and predict each fold; ``record[fold]`` is kept current and ``save`` called
    after every improvement and every finished fold, then ``done(fold, record[fold])``
    (e.g. to write the fold's overlay). Returns the predicted cells (with
    a ``fold`` column) of every fold run.

    Raises
    ------
    ConfigError
        ``only`` names an unknown fold, or a fold's tables have no cell any experiment
        simulates.
    """
    cv = cfg.cross_validation
    folds = {k: tuple(v) for k, v in cv.folds.items()}
    names = list(folds) if only is None else only
    unknown = sorted(set(names) - set(folds))
    if unknown:
        raise ConfigError([f"{source}: --fold {unknown[0]}: not a fold ({', '.join(folds)})"])
    predicted = []
    for fold in names:
        sub = fold_setup(cfg, fold)
        split = fold_protocol(
            PROTOCOLS[cfg.protocol], fold, folds, fold_configs(cfg, source, folds[fold])
        )
        entry: dict[str, Any] = {"tables": list(folds[fold]), "status": "running"}
        entry["training"] = [e.config for e in sub.experiments]
        record[fold] = entry
        t0 = time.perf_counter()
        ev = make_evaluator(sub, split=split, scratch=out_dir / f"scratch-{fold}")
        ev.on_eval = _on_eval(ev, fold, entry, progress, save)
        plans = ev.holdout_plans()
        if not plans:
            raise ConfigError(
                [f"{source}: cross_validation.folds.{fold}: no experiment simulates a cell of "
                 f"tables {list(folds[fold])}"]
            )  # fmt: skip
        try:
            optimise(ev)
            if ev.best is None or not np.isfinite(ev.best.cells["simulated"].to_numpy(float)).any():
                entry.update(status="failed", n_evaluations=ev.n_evals)
                save()
                raise FoldFailed(
                    f"{source}: fold {fold}: every one of the {ev.n_evals} evaluated point(s) "
                    f"failed in every training run ({ev.last_failure or 'no run finished'})"
                )
            cells, _ = ev.simulate(plans, ev.best.values)
        except FoldFailed:
            raise
        except BaseException:
            entry["status"] = "interrupted"
            entry["n_evaluations"] = ev.n_evals
            save()
            raise
        cells = cells.assign(fold=fold)
        scores = cv_scores(cells)
        entry.update(
            status="finished",
            parameters=dict(ev.best.values),
            objective=ev.best.objective,
            n_evaluations=ev.n_evals,
            wall_s=round(time.perf_counter() - t0, 1),
            train=summarise(ev.best.cells),
            predicted={k: scores[k] for k in ("adaptive", "high_motion_adaptive", "baseline")},
            cells=cell_records(cells.drop(columns="fold")),
        )
        save()
        if done is not None:
            done(fold, entry)
        a = scores["adaptive"].get("median_factor", float("nan"))
        b = scores["baseline"].get("median_factor", float("nan"))
        echo(
            f"fold {fold} (Tables {', '.join(map(str, folds[fold]))}): {ev.n_evals} evaluations "
            f"in {entry['wall_s']:.0f} s, training objective {ev.best.objective:.4g}; "
            f"predicted median x{a:.3g} adaptive, x{b:.3g} baseline"
        )
        predicted.append(cells)
    return pd.concat(predicted, ignore_index=True) if predicted else pd.DataFrame()


def _on_eval(ev: Evaluator, fold: str, entry: dict, progress, save) -> Callable:
    def on_eval(e: Evaluation, best: Evaluation) -> None:
        progress(fold, ev.n_evals, e, best)
        if e is best:
            entry.update(parameters=dict(best.values), objective=best.objective)
            entry["n_evaluations"] = ev.n_evals
            save()

    return on_eval


def predicted_cells(record: dict[str, Any]) -> pd.DataFrame:
    """The finished folds' predicted cells from ``calibration.json``'s ``folds``."""
    frames = [
        pd.DataFrame(f["cells"]).assign(fold=name)
        for name, f in record.items()
        if f.get("status") == "finished" and f.get("cells")
    ]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def score_lines(scores: dict[str, Any]) -> list[str]:
    """The cross-validated scores in a few lines (a median never without its x1.5 share),
    the conformal band (:func:`~npmdm_cli.published.bands.band_lines`: its pooled q, the
    coverage of the leave-one-fold-out bands, per fold), then the out-of-fold claims (:func:`~npmdm_cli.calibration.cv_claims.claims_lines`)."""
    lines = [
        f"cross-validated over folds {', '.join(scores['scored_folds']) or '(none)'}"
        + (
            f" (left out, looked at: {', '.join(scores['looked_at'])})"
            if scores["looked_at"]
            else ""
        )
    ]
    for key, label in (
        ("adaptive", "adaptive cells"),
        ("high_motion_adaptive", "high-motion adaptive (Tables 8/9, 18/19)"),
        ("baseline", "baseline cells"),
    ):
        s = scores[key]
        if "median_factor" in s:
            lines.append(
                f"  {label}: {s['n']} cells, median x{s['median_factor']:.3g} "
                f"(|log10| {s['median_abs_log10']:.3f}), {s['within_x1_5']:.0%} within x1.5"
            )
        else:
            lines.append(f"  {label}: {s['n']} cells, none with a value")
    band = scores.get("band")
    if band:
        lines += ["  " + line for line in band_lines(band)]
    if scores.get("claims"):
        lines += ["  " + line for line in claims_lines(scores["claims"])]
    return lines


__all__ = [
    "FoldFailed",
    "fold_configs",
    "fold_setup",
    "predicted_cells",
    "run_folds",
    "score_lines",
]
