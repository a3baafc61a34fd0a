"""What a calibration writes: ``calibration.json``, the fitted-vs-published plot, the overlay.

The overlay (``configs/machine/<name>.yaml``) is the committed result: the fitted values as
dotted keys under ``set``, with the objective they gave. Any experiment uses it as a list
of ``--set`` overrides (:func:`overlay_sets`): ``npmdm reproduce --model NAME`` resolves
``NAME`` under ``configs/machine/`` (:func:`resolve_overlay`).
"""

from __future__ import annotations

import difflib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from pydantic import ValidationError

from npmdm_cli.config.loader import ConfigError, format_validation_error, load_yaml
from npmdm_cli.models.parameters import Strict
from npmdm_cli.study.records import atomic_write_text

#: Bands drawn on the plot and counted in the summary: x1.25 (|log10| <= 0.097) and x2.
BANDS = (1.25, 2.0)


class Overlay(Strict):
    """A fitted model: dotted config keys and values, with where they came from."""

    name: str
    calibration: str = ""
    protocol: str = ""
    objective: float | None = None
    summary: dict[str, Any] = {}
    set: dict[str, float | int | str]
    only: dict[str, list[str]] = {}
    """Keys fitted in some experiments only (the calibration's ``parameters.KEY.only``):
    key -> the catalogue config names (file stems) it applies to; other keys apply to all."""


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


def plot_fit(cells: pd.DataFrame, path: Path, title: str) -> None:
    """Simulated vs published, log-log, training filled and hold-out hollow, with the
    x1.25 and x2 bands around the diagonal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = cells[np.isfinite(cells["simulated"].astype(float)) & (cells["simulated"] > 0)]
    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    if len(ok):
        lo = float(min(ok["published"].min(), ok["simulated"].min())) / 2
        hi = float(max(ok["published"].max(), ok["simulated"].max())) * 2
    else:
        lo, hi = 0.1, 1e4
    xs = np.array([lo, hi])
    ax.plot(xs, xs, "k-", lw=0.8)
    for b, alpha in zip(BANDS, (0.25, 0.12), strict=True):
        ax.fill_between(xs, xs / b, xs * b, color="C2", alpha=alpha, lw=0, label=f"x{b:g}")
    for split, style in (("train", {"mfc": None}), ("holdout", {"mfc": "none"})):
        sub = ok[ok["split"] == split]
        for i, metric in enumerate(("max_error_nm", "rmse_nm")):
            s = sub[sub["metric"] == metric]
            if len(s):
                ax.plot(
                    s["published"], s["simulated"], "o" if i == 0 else "s", ls="none",
                    color=f"C{0 if split == 'train' else 3}", ms=5, **style,
                    label=f"{split} {metric.removesuffix('_nm')} ({len(s)})",
                )  # fmt: skip
    ax.set(xscale="log", yscale="log", xlim=(lo, hi), ylim=(lo, hi))
    ax.set_xlabel("published (nm)")
    ax.set_ylabel("simulated (nm)")
    missing = len(cells) - len(ok)
    ax.set_title(f"{title}" + (f" ({missing} cells without a value)" if missing else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small", loc="upper left")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_overlay(path: Path, overlay: Overlay, header: str) -> None:
    """The overlay YAML, with a comment header saying how it was made."""
    body = yaml.safe_dump(overlay.model_dump(mode="json"), sort_keys=False, width=100)
    text = "".join(f"# {line}\n" for line in header.splitlines()) + body
    atomic_write_text(path, text)


def read_overlay(path: Path) -> Overlay:
    """Load and validate an overlay; problems are one-line ConfigErrors."""
    raw, lines = load_yaml(path)
    try:
        return Overlay.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, str(path), lines, data=raw)) from None


def resolve_overlay(model: str, configs_dir: Path = Path("configs")) -> Path:
    """``--model NAME``: ``configs/machine/NAME.yaml``, or a path to an overlay file."""
    p = Path(model)
    if p.suffix in (".yaml", ".yml") and p.is_file():
        return p
    cand = Path(configs_dir) / "machine" / f"{model}.yaml"
    if cand.is_file():
        return cand
    have = sorted(x.stem for x in (Path(configs_dir) / "machine").glob("*.yaml"))
    near = difflib.get_close_matches(model, have, n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    raise ConfigError(
        [f"--model {model}: no overlay {cand} (models: {', '.join(have) or 'none'}){hint}"]
    )


def overlay_sets(path: Path, config: str | None = None) -> list[str]:
    """The overlay as ``--set KEY=VALUE`` items (``repr`` round-trips every float).

    ``config`` is the experiment's config name (its file stem): a key fitted with ``only:``
    applies only to the configs listed there (e.g. the thesis simulation's noise level is
    not put into the noise-free Table 2), and a tagged key ``PATH@TAG`` replaces ``PATH``
    there (:func:`npmdm_cli.calibration.config.scoped_values`). Without ``config`` every
    plain key applies.
    """
    from npmdm_cli.calibration.config import scoped_values

    ov = read_overlay(path)
    values = scoped_values(ov.set, dict(ov.only), config)
    return [f"{k}={v!r}" for k, v in values.items()]
