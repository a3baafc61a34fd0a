"""A fitted point as a machine model (the overlay ``--model`` runs), and the outcome lines."""

from __future__ import annotations

import os
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from npmdm_cli.calibration.config import CalibrationConfig, with_also
from npmdm_cli.calibration.output import FittedOn, Overlay, read_overlay, split_parts, write_overlay
from npmdm_cli.calibration.registry import fitted_under
from npmdm_cli.config.errors import ConfigError


def write_fitted_overlay(
    cfg: CalibrationConfig,
    config: Path,
    results_root: Path,
    *,
    values: dict[str, Any],
    objective: float,
    scores: dict[str, Any],
    path: Path,
    name: str | None = None,
    training: list[str] | None = None,
) -> Path:
    """Fitted values as a machine model for ``--model`` at ``path``; returns ``path``.

    ``name`` and ``training`` (experiment configs) default to the calibration's own: a
    fold's overlay gives its name and the experiments its fit saw.
    """
    ov_path = path
    name = name or cfg.name
    plant, implementation = split_parts({**cfg.fixed, **with_also(cfg, values)})
    status = "thesis_simulation" if cfg.protocol == "thesis_simulation" else "hypothesis"
    try:  # a re-fit keeps the status given to the model (adopting one is a review's call)
        old = read_overlay(ov_path) if ov_path.is_file() else None
        status = old.status if old is not None and old.name == name else status
    except ConfigError:
        pass
    ov = Overlay(
        name=name,
        status=status,
        description=cfg.description,
        fitted_on=FittedOn(
            calibration=str(config),
            protocol=cfg.protocol,
            training=[
                f"{e.config}: Tables {', '.join(map(str, e.tables))} ({', '.join(e.controllers)})"
                for e in cfg.experiments
                if training is None or e.config in training
            ],
        ),
        objective=objective,
        scores=scores,
        plant=plant,
        implementation=implementation,
        only={k: list(p.only) for k, p in cfg.parameters.items() if p.only},
        fitted_under=fitted_under(cfg, config),
    )
    write_overlay(
        ov_path, ov, f"Fitted by `npmdm calibrate {config}` ({datetime.now(UTC).isoformat()}).\n"
        f"Use: npmdm run CONFIG --model {os.path.normpath(ov_path)}; --check compares `objective` (1 %).\n"
        "status: a new model is a hypothesis until it is reviewed and set `adopted` by hand."
    )  # fmt: skip
    return ov_path


def report_lines(doc: dict[str, Any]) -> list[str]:
    """The outcome in a few lines: values, objective, train and hold-out errors."""
    lines = [f"{doc['name']}: {doc['n_evaluations']} evaluations, objective {doc['objective']:.5g}"]
    lines += [f"  {k} = {v:.6g}" for k, v in doc["parameters"].items()]
    for part, s in doc.get("summary", {}).items():
        if s.get("n") and "median_abs_log10" in s:
            lines.append(
                f"  {part}: {s['n']} cells, median |log10| {s['median_abs_log10']:.3f} "
                f"(x{s['median_factor']:.3g}), worst {s['worst_abs_log10']:.3f} "
                f"(x{s['worst_factor']:.3g}), {s['n_missing']} without a value"
            )
    return lines
