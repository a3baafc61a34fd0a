"""What a calibration writes: ``calibration.json``, the fitted-vs-published plot, the overlay.

The overlay is the machine model: the fitted values as dotted keys in two parts, ``plant:``
(physics) and ``implementation:`` (how the machine's controller was built), with its status,
what it was fitted on, its scores and the set-up it was fitted under (:class:`Overlay`).
Any experiment uses it as a list of ``--set`` overrides (:func:`overlay_sets`); the models
that ship with the package live in ``npmdm_cli/calibration/overlays/``
(:mod:`npmdm_cli.calibration.registry`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
import yaml
from pydantic import Field, ValidationError, model_validator

from npmdm_cli.config.errors import ConfigError, format_validation_error
from npmdm_cli.config.overrides import scoped_values
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.models.parameters import Strict
from npmdm_cli.study.records import atomic_write_text

#: Bands drawn on the plot and counted in the summary: x1.25 (|log10| <= 0.097) and x2.
BANDS = (1.25, 2.0)


#: Top-level config sections of the ``implementation:`` part: how the machine's controller
#: was built (feed-forward offsets, presets, the differentiator of Eq. 4, the DOB of
#: Eq. 33) and how its experiments were run and evaluated (the step references' generator
#: and the metric window, which the thesis leaves open), not physics. Every other section
#: (plant, sensor, ...) is ``plant:``.
IMPLEMENTATION_SECTIONS = (
    "controller_defaults",
    "controllers",
    "design",
    "feedforward",
    "estimator",
    "dob",
    "reference",
    "metrics",
)
#: The set-up a model's training experiments share (:func:`fitted_under`), checked against
#: every config it is applied to.
SETUP_KEYS = ("dob.kind", "sensor.noise_std_m", "sample_time_s", "plant.parameters")
Value = bool | float | int | str  # bool first: the smart union would read false as 0.0


def part_of(key: str) -> str:
    """``"implementation"`` or ``"plant"``: the overlay part a dotted config key belongs to."""
    return "implementation" if key.split(".", 1)[0] in IMPLEMENTATION_SECTIONS else "plant"


class FittedOn(Strict):
    """What a model was fitted on: calibration config, protocol, training cells, and the
    published tables its structure was chosen after looking at (``looked_at_tables``: a
    hypothesis formed on them, whose cells there are no clean test of it; a
    cross-validation's looked-at folds are its ``scores.cross_validated.looked_at``)."""

    calibration: str = ""
    protocol: str = ""
    training: list[str] = []
    looked_at_tables: list[str] = []


class Overlay(Strict):
    """A machine model: dotted config keys in two parts, with where they came from.

    ``plant`` holds physics (friction, sensor, structure ...); ``implementation`` holds
    hypotheses on how the machine's controller was implemented (:func:`part_of`).
    """

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    status: Literal["adopted", "hypothesis", "thesis_simulation"] = "hypothesis"
    description: str = ""
    fitted_on: FittedOn = FittedOn()
    objective: float | None = None
    scores: dict[str, Any] = {}
    plant: dict[str, Value] = {}
    implementation: dict[str, Value] = {}
    only: dict[str, list[str]] = {}
    """Keys fitted in some experiments only (the calibration's ``parameters.KEY.only``):
    key -> the catalogue config names (file stems) it applies to; other keys apply to all."""
    fitted_under: dict[str, list[Value]] = {}
    """Set-up of the training experiments (:data:`SETUP_KEYS` -> the values they used)."""

    @model_validator(mode="after")
    def _parts(self) -> Overlay:
        for part in ("plant", "implementation"):
            wrong = [k for k in getattr(self, part) if part_of(k) != part]
            if wrong:
                raise ValueError(f"{part}: {', '.join(wrong)} belong under {part_of(wrong[0])}:")
        stray = sorted(set(self.only) - set(self.values))
        if stray:
            raise ValueError(f"only: {', '.join(stray)} are in neither plant: nor implementation:")
        return self

    @property
    def values(self) -> dict[str, Value]:
        """Both parts as one mapping of dotted keys (plant first)."""
        return {**self.plant, **self.implementation}


def split_parts(values: dict[str, Value]) -> tuple[dict[str, Value], dict[str, Value]]:
    """``(plant, implementation)`` of a flat mapping of dotted keys, order kept."""
    plant = {k: v for k, v in values.items() if part_of(k) == "plant"}
    impl = {k: v for k, v in values.items() if part_of(k) == "implementation"}
    return plant, impl


def abs_log10(cells: pd.DataFrame) -> np.ndarray:
    r = cells["ratio"].to_numpy(dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(np.log10(r))


def summarise(cells: pd.DataFrame) -> dict[str, Any]:
    """Count, median and worst |log10 ratio|, share within x1.25 / x2, cells without a value."""
    a = abs_log10(cells)
    fin = a[np.isfinite(a)]
    out: dict[str, Any] = {"n": int(len(a)), "n_missing": int(len(a) - len(fin))}
    if len(fin):
        out.update(
            median_abs_log10=float(np.median(fin)),
            worst_abs_log10=float(np.max(fin)),
            median_factor=float(10 ** np.median(fin)),
            worst_factor=float(10 ** np.max(fin)),
            **{f"within_x{b:g}": int((fin <= math.log10(b) + 1e-12).sum()) for b in BANDS},
        )
    return out


def summary(cells: pd.DataFrame, train_tables: tuple) -> dict[str, Any]:
    """Train and hold-out separately; hold-out split into cells of training tables (other
    columns) and of hold-out tables."""
    tr = cells[cells["split"] == "train"]
    ho = cells[cells["split"] == "holdout"]
    in_train_tables = ho["table"].isin(list(train_tables))
    return {
        "train": summarise(tr),
        "holdout": summarise(ho),
        "holdout_columns_of_training_tables": summarise(ho[in_train_tables]),
        "holdout_tables": summarise(ho[~in_train_tables]),
        # per table and split, e.g. to tell a hypothesis's clean hold-out tables from those
        # it was formed on (H3 and Tables 8/9)
        "per_table": {
            str(t): {sp: summarise(g[g["split"] == sp]) for sp in sorted(set(g["split"]))}
            for t, g in cells.groupby(cells["table"].astype(str), sort=False)
        },
    }


def cell_records(cells: pd.DataFrame) -> list[dict[str, Any]]:
    def num(x: float) -> float | None:
        return float(x) if np.isfinite(x) else None

    return [
        {
            "table": r["table"],
            "row": r["row"],
            "controller": r["controller"],
            "metric": r["metric"],
            "published": float(r["published"]),
            "simulated": num(float(r["simulated"])),
            "ratio": num(float(r["ratio"])),
            "split": r["split"],
            "weight": float(r["weight"]),
            "experiment": r["experiment"],
        }
        for _, r in cells.iterrows()
    ]


def write_json(path: Path, doc: dict[str, Any]) -> None:
    """Atomically (temporary file + os.replace): an interrupt never leaves half a file."""
    atomic_write_text(path, json.dumps(doc, indent=2, default=str) + "\n")


#: The bands drawn around the diagonal of ``fit.png``: x1.5 is the "reproduced" bar of
#: :mod:`npmdm_cli.published.verdicts`, x1.25 and x2 the summary's counts.
PLOT_BANDS = (1.25, 1.5, 2.0)


def plot_fit(cells: pd.DataFrame, path: Path, title: str) -> None:
    """Simulated vs published, log-log, one axes per metric (max error, RMSE), training
    filled and hold-out hollow, with the x1.25, x1.5 and x2 bands around the diagonal."""
    import matplotlib  # late: only when a fit is plotted

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = cells[np.isfinite(cells["simulated"].astype(float)) & (cells["simulated"] > 0)]
    metrics = (("max_error_nm", "max error"), ("rmse_nm", "RMSE"))
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 5.6))
    for ax, (metric, label) in zip(axes, metrics, strict=True):
        m = ok[ok["metric"] == metric]
        if len(m):
            lo = float(min(m["published"].min(), m["simulated"].min())) / 2
            hi = float(max(m["published"].max(), m["simulated"].max())) * 2
        else:
            lo, hi = 0.1, 1e4
        xs = np.array([lo, hi])
        ax.plot(xs, xs, "k-", lw=0.8)
        for b, alpha in zip(PLOT_BANDS, (0.28, 0.16, 0.08), strict=True):
            ax.fill_between(xs, xs / b, xs * b, color="C2", alpha=alpha, lw=0, label=f"x{b:g}")
        for split, style in (("train", {"mfc": None}), ("holdout", {"mfc": "none"})):
            sub = m[m["split"] == split]
            if len(sub):
                ax.plot(
                    sub["published"], sub["simulated"], "o" if split == "train" else "s",
                    ls="none", color=f"C{0 if split == 'train' else 3}", ms=5, **style,
                    label=f"{split} ({len(sub)})",
                )  # fmt: skip
        ax.set(xscale="log", yscale="log", xlim=(lo, hi), ylim=(lo, hi))
        ax.set_xlabel(f"published {label} (nm)")
        ax.set_ylabel(f"simulated {label} (nm)")
        ax.set_title(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="x-small", loc="upper left")
    missing = len(cells) - len(ok)
    fig.suptitle(f"{title}" + (f" ({missing} cells without a value)" if missing else ""))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_overlay(path: Path, overlay: Overlay, header: str) -> None:
    """The overlay YAML, with a comment header saying how it was made."""
    body = yaml.safe_dump(overlay.model_dump(mode="json"), sort_keys=False, width=100)
    text = "".join(f"# {line}\n" for line in header.splitlines()) + body
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, text)


def read_overlay(path: Path) -> Overlay:
    """Load and validate an overlay; every problem is one line of a ConfigError.

    A top-level key the schema does not know (e.g. a model value outside ``plant:`` and
    ``implementation:``, or a ``set:`` list of ``--set`` items) is refused before
    validation, with the line that names it.
    """
    raw, lines = load_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError([f"{path}: an overlay is a mapping (name, status, plant, ...)"])
    stray = [k for k in raw if k not in Overlay.model_fields]
    if stray:
        where = f"{path}:{lines[(stray[0],)]}" if (stray[0],) in lines else str(path)
        raise ConfigError(
            [f"{where}: {', '.join(map(str, stray))}: not an overlay key; a model's values go "
             "under plant: (physics) or implementation: (how the controller was built)"]
        )  # fmt: skip
    try:
        return Overlay.model_validate(raw)
    except ValidationError as exc:
        problems = format_validation_error(exc, str(path), lines, data=raw)
        raise ConfigError(["; ".join(problems)]) from None


def overlay_sets(path: Path, config: str | None = None) -> list[str]:
    """The overlay as ``--set KEY=VALUE`` items (``repr`` round-trips every float).

    ``config`` is the experiment's config name (its file stem): a key fitted with ``only:``
    applies only to the configs listed there (e.g. the thesis simulation's noise level is
    not put into the noise-free Table 2), and a tagged key ``PATH@TAG`` replaces ``PATH``
    there (:func:`npmdm_cli.config.overrides.scoped_values`). Without ``config`` every
    plain key applies.
    """
    ov = read_overlay(path)
    values = scoped_values(ov.values, dict(ov.only), config)
    return [f"{k}={v!r}" for k, v in values.items()]
