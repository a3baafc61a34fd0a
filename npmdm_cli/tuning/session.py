"""``npmdm tune``: fit the tunable parameters, judge baseline and tuned, write the overlay.

The fit writes ``RESULTS/<name>/tune.json`` atomically on every improvement (Ctrl-C or
SIGTERM keep the best point so far there, and in the overlay, status ``interrupted``).
After the fit the baseline (the controller as the config gives it: Table 12's gains) and
the tuned point run on the training and the held-out scenarios of every model in one
batch (:mod:`.report`: ``comparison.csv``, ``tune.md``), and the controller overlay that
``npmdm run --controller-overlay`` applies is written with the record of the tuning.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml

from npmdm_cli.calibration.optimise import optimise
from npmdm_cli.calibration.output import write_json
from npmdm_cli.calibration.plans import initial_values
from npmdm_cli.calibration.session import CalibrationInterrupted, Progress
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.study.experiment import git_provenance, versions
from npmdm_cli.study.records import atomic_write_text
from npmdm_cli.study.rows import interrupted
from npmdm_cli.tuning.config import TuningConfig, overlay_path
from npmdm_cli.tuning.evaluator import TuneEvaluator
from npmdm_cli.tuning.paths import (
    is_experiment_key,
    load_tuning,
    split_values,
    tuned_controller,
    value_at,
)
from npmdm_cli.tuning.report import compare, write_report
from npmdm_cli.util.signals import interrupting_signal


class TuningFailed(Exception):
    """Every evaluated point failed in every training run: no overlay (exit 1)."""


def with_baseline_start(cfg: TuningConfig, base: dict[str, Any]) -> TuningConfig:
    """Parameters without ``initial`` start at the baseline's value where it is within the
    bounds (so the first start of ``least_squares`` is Table 12's controller)."""
    params = {}
    for key, p in cfg.parameters.items():
        if p.initial is None and not is_experiment_key(key):
            v = value_at(base, key)
            if isinstance(v, int | float) and p.bounds[0] <= v <= p.bounds[1]:
                p = p.model_copy(update={"initial": float(v)})
        params[key] = p
    return cfg.model_copy(update={"parameters": params})


def _document(cfg: TuningConfig, source: Path, ev: TuneEvaluator, status: str) -> dict:
    best = ev.best
    return {
        "name": cfg.name,
        "config": str(source),
        "status": status,
        "controller": ev.base,
        "parameters": dict(best.values or {}) if best else {},
        "objective": best.objective if best else None,
        "per_model": best.per_model if best else {},
        "penalties": best.penalties if best else {},
        "initial": initial_values(cfg),
        "bounds": {
            k: {"bounds": list(p.bounds), "scale": p.scale} for k, p in cfg.parameters.items()
        },
        "objective_config": cfg.objective.model_dump(),
        "constraints": cfg.constraints.model_dump(),
        "optimiser": cfg.optimiser.model_dump(),
        "n_evaluations": ev.n_evals,
        "jobs": ev.jobs,
        "history": ev.history,
        "updated": datetime.now(UTC).isoformat(),
        **versions(),
        **git_provenance(),
    }


def write_overlay(
    cfg: TuningConfig, ev: TuneEvaluator, path: Path, status: str, scores: dict | None = None
) -> Path:
    """The controller overlay (:mod:`npmdm_cli.config.controller_overlay`) of the best point."""
    values = dict(ev.best.values or {})
    ctrl_v, exp_v = split_values(values)
    doc = {
        "name": cfg.name,
        "status": status,
        "description": cfg.description or f"{cfg.preset()} tuned by npmdm tune",
        "controller": tuned_controller(ev.base, ctrl_v),
        "experiment": _whole_vectors(exp_v, ev),
        "tuned": {
            "parameters": values,
            "bounds": {k: [*p.bounds, p.scale] for k, p in cfg.parameters.items()},
            "training": [s.model_dump(exclude_defaults=True) for s in cfg.training],
            "held_out": [s.model_dump(exclude_defaults=True) for s in cfg.held_out],
            "objective": ev.best.objective,
            "aggregate": cfg.objective.aggregate,
            "per_model": ev.best.per_model,
            "scores": scores or {},
            "optimiser": cfg.optimiser.method,
            "seed": cfg.optimiser.seed,
            "n_evaluations": ev.n_evals,
        },
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, yaml.safe_dump(_plain(doc), sort_keys=False))
    return path


def _whole_vectors(exp_v: dict[str, Any], ev: TuneEvaluator) -> dict[str, Any]:
    """The experiment values with each indexed entry (``design.q_lqr.2``) written as its whole
    vector where every scenario had the same one (the overlay then applies to a config that
    leaves the vector to its default); an entry of vectors that differ stays indexed."""
    out: dict[str, Any] = {}
    for key, value in exp_v.items():
        parent, _, last = key.rpartition(".")
        if last.isdigit():
            found = set()
            for case in ev.cases:
                node = value_at(case.raw, parent)
                found.add(tuple(node) if isinstance(node, list | tuple) else None)
            if len(found) == 1 and None not in found:
                vector = list(out.get(parent) or found.pop())
                vector[int(last)] = value
                out[parent] = vector
                continue
        out[key] = value
    return out


def _plain(x: Any) -> Any:
    """Numbers as Python floats and ints, tuples as lists (safe_dump writes no numpy)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_plain(v) for v in x]
    if hasattr(x, "item"):
        return x.item()
    return x


def tune(
    config: Path,
    *,
    results_root: Path = Path("results"),
    jobs: int = 1,
    scheduler: str | None = None,
    max_evaluations: int | None = None,
    configs_dir: Path = Path("configs"),
    echo: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Tune ``config``; return the final tune.json document.

    Raises
    ------
    ConfigError
        Any problem with the tuning config (one line each).
    TuningFailed
        No evaluated point simulated a single training run.
    CalibrationInterrupted
        On SIGINT or SIGTERM, after tune.json and the overlay hold the best point so far.
    """
    config = Path(config)
    cfg, _ = load_tuning(config)
    if max_evaluations is not None:
        opt = cfg.optimiser.model_copy(update={"max_evaluations": max_evaluations})
        cfg = cfg.model_copy(update={"optimiser": opt})
    out_dir = Path(results_root) / cfg.name
    json_path = out_dir / "tune.json"
    ov_path = overlay_path(cfg, config, results_root)
    with Progress(cfg.name, cfg.optimiser.max_evaluations) as progress:

        def on_eval(e, best) -> None:
            if e is best:
                write_json(json_path, _document(ev.cfg, config, ev, "running"))
            progress(ev.n_evals, e, best)

        ev = TuneEvaluator(
            cfg, config, out_dir / "scratch", jobs=jobs, scheduler=scheduler,
            configs_dir=configs_dir, on_eval=on_eval,
        )  # fmt: skip
        ev.cfg = cfg = with_baseline_start(cfg, ev.base)
        try:
            optimise(ev)
            if ev.best is None:
                raise ConfigError([f"{config}: optimiser.max_evaluations: no evaluation ran"])
            if (ev.best.rows["status"] == "ok").sum() == 0:
                write_json(json_path, _document(cfg, config, ev, "failed"))
                raise TuningFailed(
                    f"{config}: every one of the {ev.n_evals} evaluated point(s) failed in every "
                    f"training run; no overlay written, details in {json_path}"
                )
            table = compare(ev)
        except BaseException as exc:
            if isinstance(exc, KeyboardInterrupt) or interrupted(exc):
                if ev.best is not None:
                    write_json(json_path, _document(cfg, config, ev, "interrupted"))
                    write_overlay(cfg, ev, ov_path, "interrupted")
                raise CalibrationInterrupted(
                    interrupting_signal(exc), json_path if ev.best is not None else None
                ) from exc
            raise
        finally:
            shutil.rmtree(ev.scratch, ignore_errors=True)
    doc = _document(cfg, config, ev, "finished")
    scores, lines = write_report(cfg, table, out_dir)
    doc["scores"] = scores
    write_json(json_path, doc)
    write_overlay(cfg, ev, ov_path, "tuned", scores)
    for line in lines:
        echo(line)
    echo(f"-> {json_path}, {out_dir / 'comparison.csv'}, {out_dir / 'tune.md'}, {ov_path}")
    return doc
