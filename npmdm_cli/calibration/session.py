"""``npmdm calibrate``: fit, evaluate the hold-out, write the results; and ``--check``.

A fit writes ``results/<name>/calibration.json`` atomically on every improvement of the
objective (so Ctrl-C keeps the best point), then at the end adds the identifiability, the
hold-out cells and the train / hold-out summary, draws ``fit.png`` and writes the overlay
(where the config's ``overlay`` names it, else ``results/<name>/<name>.yaml``), its values
split into ``plant:`` and ``implementation:`` (:func:`npmdm_cli.calibration.output.part_of`)
with the set-up of the training experiments (``fitted_under``). ``--check`` evaluates the
overlay's values once and compares the objective with the committed one
(:data:`CHECK_RTOL`).
"""

from __future__ import annotations

import os
import shutil
import signal
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration.config import (
    CalibrationConfig,
    load_calibration,
    overlay_path,
    with_also,
)
from npmdm_cli.calibration.crossval import FoldFailed, predicted_cells, run_folds, score_lines
from npmdm_cli.calibration.cv_claims import claims_record
from npmdm_cli.calibration.fitted import report_lines, write_fitted_overlay
from npmdm_cli.calibration.folds import band_record, cv_scores
from npmdm_cli.calibration.objective import Evaluation, Evaluator
from npmdm_cli.calibration.optimise import identifiability, optimise
from npmdm_cli.calibration.output import (
    cell_records,
    plot_fit,
    read_overlay,
    summary,
    write_json,
)
from npmdm_cli.calibration.plans import initial_values
from npmdm_cli.calibration.protocol import PROTOCOLS
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.study.experiment import git_provenance, versions
from npmdm_cli.study.rows import interrupted
from npmdm_cli.util.signals import interrupting_signal

#: ``--check``: the objective at the committed values may differ by this relative amount.
CHECK_RTOL = 0.01
#: Seconds between progress lines when stderr is not a terminal.
LINE_EVERY_S = 5.0


class Progress:
    """Objective and best so far: a rich live line on a terminal, a line every few seconds
    otherwise (and always the first and every improving evaluation's)."""

    def __init__(self, label: str, budget: int, stream=None):
        self.label, self.budget = label, budget
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty() and not os.environ.get("CI")
        self.last = -1e9
        self.live = None

    def __enter__(self) -> Progress:
        if self.tty:
            from rich.console import Console  # late: rich only for a live line on a terminal
            from rich.live import Live

            self.live = Live("", console=Console(file=self.stream), transient=True)
            self.live.__enter__()
        return self

    def __exit__(self, *exc) -> None:
        if self.live is not None:
            self.live.__exit__(*exc)

    def __call__(self, n: int, ev: Evaluation, best: Evaluation, part: str = "") -> None:
        text = (
            f"{self.label}{' ' + part if part else ''}: evaluation {n}/{self.budget}  objective {ev.objective:.5g}  "
            f"best {best.objective:.5g}  ({ev.wall_s:.1f} s, {ev.n_failed} failed runs)"
        )
        if self.live is not None:
            self.live.update(text)
        elif time.monotonic() - self.last >= LINE_EVERY_S or ev is best:
            print(text, file=self.stream, flush=True)
            self.last = time.monotonic()


def _document(cfg: CalibrationConfig, source: Path, ev: Evaluator, status: str) -> dict[str, Any]:
    best = ev.best
    walls = [h["wall_s"] for h in ev.history]
    return {
        "name": cfg.name,
        "config": str(source),
        "protocol": cfg.protocol,
        "status": status,
        "parameters": dict(best.values) if best else {},
        "fixed": dict(cfg.fixed),
        "objective": best.objective if best else None,
        "initial": initial_values(cfg),
        "bounds": {
            k: {"bounds": list(p.bounds), "scale": p.scale} for k, p in cfg.parameters.items()
        },
        "optimiser": cfg.optimiser.model_dump(),
        "n_evaluations": ev.n_evals,
        "evaluation_wall_s": {"median": float(np.median(walls)), "max": float(max(walls))}
        if walls
        else {},
        "jobs": ev.jobs,
        "scheduler": ev.scheduler,
        "history": ev.history,
        "cells": cell_records(best.cells) if best else [],
        "updated": datetime.now(UTC).isoformat(),
        **versions(),
        **git_provenance(),
    }


class CalibrationInterrupted(KeyboardInterrupt):
    """A fit stopped by SIGINT or SIGTERM.

    Attributes
    ----------
    signum : int
        The signal (the command exits ``128 + signum``: 130, 143).
    json_path : Path or None
        The calibration.json holding the best point so far; None when no evaluation ended.
    """

    def __init__(self, signum: int, json_path: Path | None) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum, self.json_path = signum, json_path


def calibrate(
    config: Path,
    *,
    results_root: Path = Path("results"),
    jobs: int = 1,
    scheduler: str | None = None,
    max_evaluations: int | None = None,
    holdout: bool = True,
    published: pd.DataFrame | None = None,
    echo: Callable[[str], None] = print,
    folds: list[str] | None = None,
) -> dict[str, Any]:
    """Fit ``config``; return the final calibration.json document.

    With ``cross_validation`` in the config, first fit and predict each fold
    (:func:`npmdm_cli.calibration.crossval.run_folds`; ``folds``: only these, and no fit on
    every fold), then, with ``refit_all``, fit on every fold: that fit is the overlay, and
    its scores are the cross-validated ones.

    Raises
    ------
    ConfigError
        Any problem with the calibration config (one line each).
    CalibrationInterrupted
        On SIGINT or SIGTERM, after calibration.json holds the best point so far (status
        ``interrupted``), if any evaluation ended.
    """
    config = Path(config)
    cfg, _ = load_calibration(config)
    if max_evaluations is not None:
        cfg = cfg.model_copy(
            update={
                "optimiser": cfg.optimiser.model_copy(update={"max_evaluations": max_evaluations})
            }
        )
    if folds and cfg.cross_validation is None:
        raise ConfigError([f"{config}: --fold: the config has no cross_validation section"])
    if max_evaluations is not None and cfg.cross_validation is not None:
        cv = cfg.cross_validation.model_copy(update={"max_evaluations": max_evaluations})
        cfg = cfg.model_copy(update={"cross_validation": cv})
    out_dir = Path(results_root) / cfg.name
    json_path = out_dir / "calibration.json"
    extra: dict[str, Any] = {}
    if cfg.cross_validation is not None:
        extra = _cross_validate(
            cfg, config, out_dir, json_path, jobs, scheduler, published, echo, folds
        )
        if folds is not None or not cfg.cross_validation.refit_all:
            doc = {**_header(cfg, config, "cross-validated"), **extra}
            write_json(json_path, doc)
            echo(f"-> {json_path}, {out_dir / 'folds'}")
            return doc
    budget = cfg.optimiser.max_evaluations
    with Progress(cfg.name, budget) as progress:

        def on_eval(e: Evaluation, best: Evaluation) -> None:
            if e is best:
                write_json(json_path, {**_document(cfg, config, ev, "running"), **extra})
            progress(ev.n_evals, e, best)

        ev = Evaluator(
            cfg, config, out_dir / "scratch", jobs=jobs, scheduler=scheduler,
            published=published, on_eval=on_eval,
        )  # fmt: skip
        try:
            optimise(ev)
            if ev.best is None:
                raise ConfigError([f"{config}: optimiser.max_evaluations: no evaluation ran"])
            _check_some_point_ran(config, ev, json_path)
            ident = identifiability(ev, ev.best.values)
            cells = ev.best.cells
            if holdout:
                hold, _ = ev.simulate(ev.holdout_plans(), ev.best.values)
                cells = pd.concat([cells, hold], ignore_index=True)
        except BaseException as exc:
            if isinstance(exc, KeyboardInterrupt) or interrupted(exc):
                if ev.best is not None:
                    write_json(json_path, {**_document(cfg, config, ev, "interrupted"), **extra})
                raise CalibrationInterrupted(
                    interrupting_signal(exc), json_path if ev.best is not None else None
                ) from exc
            raise
        finally:
            shutil.rmtree(ev.scratch, ignore_errors=True)
    return _finish(cfg, config, ev, cells, ident, json_path, echo, extra)


def _header(cfg: CalibrationConfig, source: Path, status: str) -> dict[str, Any]:
    return {
        "name": cfg.name,
        "config": str(source),
        "protocol": cfg.protocol,
        "status": status,
        "updated": datetime.now(UTC).isoformat(),
        **versions(),
        **git_provenance(),
    }


def _cross_validate(
    cfg: CalibrationConfig,
    config: Path,
    out_dir: Path,
    json_path: Path,
    jobs: int,
    scheduler: str | None,
    published: pd.DataFrame | None,
    echo: Callable[[str], None],
    only: list[str] | None,
) -> dict[str, Any]:
    """Run the folds; the ``folds`` and ``cross_validation`` entries of calibration.json.

    Each fold's values are written as an overlay ``folds/<fold>.yaml`` as the fold ends.
    """
    record: dict[str, Any] = {}

    def save() -> None:
        write_json(json_path, {**_header(cfg, config, "cross-validating"), "folds": record})

    cv = cfg.cross_validation
    # every experiment, cell and bound checked once before the first fold starts
    Evaluator(
        cfg, config, out_dir / "scratch-all", published=published, split=PROTOCOLS[cfg.protocol]
    )
    budget = cv.max_evaluations or cfg.optimiser.max_evaluations
    with Progress(f"{cfg.name} fold", budget) as progress:

        def make(sub, split, scratch):
            return Evaluator(
                sub, config, scratch, jobs=jobs, scheduler=scheduler, published=published,
                split=split,
            )  # fmt: skip

        def done(fold: str, entry: dict[str, Any]) -> None:
            write_fitted_overlay(
                cfg, config, out_dir.parent, values=entry["parameters"],
                objective=entry["objective"], scores={"fold": fold, **entry["predicted"]},
                path=out_dir / "folds" / f"{fold}.yaml", name=f"{cfg.name}.{fold}",
                training=entry["training"],
            )  # fmt: skip

        try:
            run_folds(
                cfg, config, out_dir, record=record, save=save, make_evaluator=make,
                progress=lambda fold, n, e, best: progress(n, e, best, fold),
                only=only, echo=echo, done=done,
            )  # fmt: skip
        except FoldFailed as exc:  # nothing fitted in that fold: exit 1, no overlay
            raise CalibrationFailed(f"{exc}; details in {json_path}") from None
        except BaseException as exc:
            if isinstance(exc, KeyboardInterrupt) or interrupted(exc):
                save()
                raise CalibrationInterrupted(interrupting_signal(exc), json_path) from exc
            raise
        finally:
            for scratch in out_dir.glob("scratch-*"):
                shutil.rmtree(scratch, ignore_errors=True)
    predicted = predicted_cells(record)
    scores = cv_scores(predicted, cv.looked_at)
    scores["band"] = band_record(predicted, scores["scored_folds"])
    if len(predicted):  # the claims judged on the out-of-fold predictions
        scores["claims"] = claims_record(record, cv.looked_at)
    for line in score_lines(scores):
        echo(line)
    return {"folds": record, "cross_validation": scores}


class CalibrationFailed(Exception):
    """Every evaluated point failed: nothing was fitted (exit code 1, no overlay)."""


def _check_some_point_ran(config: Path, ev: Evaluator, json_path: Path) -> None:
    """Raise :class:`CalibrationFailed` if no evaluation simulated a single training cell.

    The best point of such a search is an arbitrary one of equal penalties: its overlay
    would be a model no run can use. calibration.json is kept (status ``failed``) with
    every point's failed runs.
    """
    if np.isfinite(ev.best.cells["simulated"].to_numpy(dtype=float)).any():
        return
    write_json(json_path, _document(cfg=ev.cfg, source=config, ev=ev, status="failed"))
    reasons = ev.last_failure or "no run finished"
    raise CalibrationFailed(
        f"{config}: every one of the {ev.n_evals} evaluated point(s) failed in every training "
        f"run ({reasons}); no overlay written, details in {json_path}"
    )


def _finish(
    cfg: CalibrationConfig,
    config: Path,
    ev: Evaluator,
    cells: pd.DataFrame,
    ident: dict,
    json_path: Path,
    echo: Callable[[str], None],
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Write the finished calibration.json, fit.png and the overlay; echo the outcome."""
    out_dir = json_path.parent
    doc = {**_document(cfg, config, ev, "finished"), **(extra or {})}
    doc["cells"] = cell_records(cells)
    doc["summary"] = summary(cells, ev.protocol.train_tables)
    doc["identifiability"] = ident
    write_json(json_path, doc)
    plot_fit(
        cells,
        out_dir / "fit.png",
        f"{cfg.name} ({cfg.protocol}): objective {ev.best.objective:.4g}",
    )
    scores = dict(doc["summary"])
    if "cross_validation" in doc:
        scores["cross_validated"] = doc["cross_validation"]
    ov_path = write_fitted_overlay(
        cfg, config, out_dir.parent, values=ev.best.values, objective=ev.best.objective,
        scores=scores, path=overlay_path(cfg, config, out_dir.parent),
    )  # fmt: skip
    for line in report_lines(doc):
        echo(line)
    echo(f"-> {json_path}, {out_dir / 'fit.png'}, {ov_path}")
    return doc


def check(
    config: Path,
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    results_root: Path = Path("results"),
    echo: Callable[[str], None] = print,
) -> int:
    """Evaluate the overlay's committed values once; 0 if the objective is within
    :data:`CHECK_RTOL` of the committed one, 1 on drift."""
    config = Path(config)
    cfg, _ = load_calibration(config)
    path = overlay_path(cfg, config, results_root)
    if not path.is_file():
        raise ConfigError([f"{config}: no committed overlay {path} (run npmdm calibrate first)"])
    ov = read_overlay(path)
    values = ov.values
    keys = set(with_also(cfg, dict.fromkeys(cfg.parameters, 0.0))) | set(cfg.fixed)
    stale = [k for k, v in cfg.fixed.items() if values.get(k) != v]
    if set(values) != keys or stale or ov.objective is None:
        raise ConfigError(
            [f"{path}: plant/implementation: keys {sorted(values)} differ from {config}'s parameters and "
             f"fixed {sorted(keys)}, a fixed value differs {stale}, or no objective "
             "(recalibrate)"]
        )  # fmt: skip
    ev = Evaluator(
        cfg, config, Path(results_root) / cfg.name / "scratch-check", jobs=jobs, scheduler=scheduler
    )
    try:
        e, _ = ev.evaluate({k: values[k] for k in cfg.parameters}, count=False)
    finally:
        shutil.rmtree(ev.scratch, ignore_errors=True)
    rel = abs(e.objective - ov.objective) / abs(ov.objective) if ov.objective else abs(e.objective)
    verdict = "ok" if rel <= CHECK_RTOL else "DRIFT"
    echo(
        f"{cfg.name}: objective {e.objective:.6g} vs committed {ov.objective:.6g} "
        f"({rel:.2%}, tolerance {CHECK_RTOL:.0%}) in {e.wall_s:.1f} s: {verdict}"
    )
    return 0 if rel <= CHECK_RTOL else 1
