"""``npmdm models``: the machine models that ship with npmdm, as a table.

One row per model: its status, what it was fitted on, and its training and hold-out
scores (the median factor simulated/published and the cells within a factor 2); a
cross-validated hold-out names its folds as thesis tables ("Tables 16/17").
"""

from __future__ import annotations

from typing import Any

from npmdm_cli.cli.app import app, guarded, say
from npmdm_cli.cli.tables import print_table
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.published.judged import fitted_text as cells_text
from npmdm_cli.published.judged import looked_at_text

#: An overlay's ``status`` as the table shows it.
STATUS_TEXT = {
    "adopted": "adopted",
    "hypothesis": "hypothesis",
    "thesis_simulation": "simulation",
}


def fold_text(fold: str) -> str:
    """A cross-validation fold by its thesis tables: ``t1617`` is ``Tables 16/17``."""
    from npmdm_cli.calibration.protocol import FOLDS

    tables = FOLDS.get(fold)
    return f"Tables {'/'.join(map(str, tables))}" if tables else fold


def _factor(score: dict) -> str:
    return f"x{score['median_factor']:.2f}" if "median_factor" in score else "-"


def score_text(scores: dict[str, Any], split: str) -> str:
    """``x1.08, 108/108 within x2`` for ``split`` ("train", "holdout"), or what stands in."""
    s = scores.get(split) or {}
    if s.get("n") and "median_factor" in s:
        return f"{_factor(s)}, {s.get('within_x2', 0)}/{s['n']} within x2"
    cv = scores.get("cross_validated") if split == "holdout" else None
    if cv:
        folds = ", ".join(fold_text(f) for f in cv.get("scored_folds", []))
        adaptive, baseline = _factor(cv.get("adaptive") or {}), _factor(cv.get("baseline") or {})
        return f"cross-validated on {folds}: adaptive {adaptive}, baseline {baseline}"
    return "not scored"


def fitted_text(training: list[str], protocol: str) -> str:
    """``Tables 4-9 (pi_sfc, old_mrac_machine), machine protocol`` from an overlay's
    ``fitted_on.training`` entries, in the report's words
    (:func:`npmdm_cli.published.judged.fitted_text`: tables with the same columns together)."""
    on = cells_text([{"training": list(training)}]) or "nothing"
    return f"{on}, {protocol} protocol" if protocol else on


def model_rows() -> list[list[str]]:
    """``[model, status, fitted on, training, hold-out]`` per shipped model."""
    from npmdm_cli.calibration.output import read_overlay
    from npmdm_cli.calibration.registry import is_ensemble, read_ensemble, shipped

    rows = []
    for name, path in shipped().items():
        try:
            if is_ensemble(path):
                ens = read_ensemble(path)
                rows.append(
                    [
                        name,
                        "ensemble",
                        f"members {', '.join(ens.members)}",
                        "-",
                        f"rule: {ens.rule}",
                    ]
                )
                continue
            ov = read_overlay(path)
        except ConfigError as exc:
            rows.append([name, "unreadable", exc.problems[0], "-", "-"])
            continue
        rows.append(
            [
                name,
                STATUS_TEXT.get(ov.status, ov.status),
                fitted_text(ov.fitted_on.training, ov.fitted_on.protocol),
                score_text(ov.scores, "train"),
                score_text(ov.scores, "holdout") + _looked_at(ov.fitted_on.looked_at_tables),
            ]
        )
    return rows


def _looked_at(tables: list[str]) -> str:
    """What a hold-out score cannot claim: the tables the structure was chosen by."""
    return f"; {looked_at_text(tables)}" if tables else ""


@app.command("models")
@guarded
def models_cmd() -> None:
    """List the shipped machine models: status, training and hold-out scores, what each
    was fitted on (use one with run/reproduce --model NAME)."""
    header = ["model", "status", "fitted on", "training", "hold-out"]
    print_table("machine models (scores: median factor simulated/published)", header, model_rows())
    say("apply one with npmdm run CONFIG --model NAME (docs/machine-model.md)")
