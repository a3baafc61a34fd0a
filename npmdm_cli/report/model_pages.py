"""The "nominal and calibrated" section of the catalogue report (``reproduce --model``).

:func:`npmdm_cli.thesis.calibrated.reproduce_model` writes ``<results>/models/`` with
``side_by_side.csv`` (each published cell: published, then simulated and ratio per model)
and ``claims_side_by_side.csv`` (each claim: published, then simulated and verdict per
model). This module turns them into report blocks (:mod:`npmdm_cli.report.render`):

* per thesis table and metric: median and worst |log10(simulated / published)| of each
  model, and how many cells are within x1.25 and x2 (the calibration's target bands);
* the claims, one column pair per model, with the count that hold;
* per experiment, ``models/plots/<experiment>.png``: the published values (grey, hollow,
  dashed), the nominal simulation (thin, dotted, crosses) and the calibrated one (solid,
  filled), one colour per controller (:func:`overlay_plot`).

For an ensemble model (``low_<model>`` / ``high_<model>`` columns, ``models/<model>/bands.json``)
the section opens with the coverage and median band width per group of cells, and each
figure shades the band low..high of each controller around the central line (the
published markers on top) with the experiment's coverage in its title.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.analysis.labels import metric_label
from npmdm_cli.analysis.metrics import METRIC_LABELS
from npmdm_cli.published.bands import (
    LEAVE_ONE_FOLD_OUT,
    POOLED,
    coverage,
    coverage_title,
    fold_band_lines,
    times,
)
from npmdm_cli.published.evaluation import claims_held, verdict
from npmdm_cli.published.judged import claims_mark, fit_records, table_list
from npmdm_cli.report import plots as P
from npmdm_cli.report.axes import LOG_SPAN, axis_quantity, decade_ticks, log_axis
from npmdm_cli.report.claims import left_out

_BANDS = (1.25, 2.0)


def _abs_log10(r: pd.Series) -> np.ndarray:
    r = pd.to_numeric(r, errors="coerce").to_numpy(dtype=float)
    r = r[np.isfinite(r) & (r > 0)]
    return np.abs(np.log10(r))


def _span(r: pd.Series) -> str:
    a = _abs_log10(r)
    if not a.size:
        return "–"
    within = "/".join(str(int((a <= math.log10(b) + 1e-12).sum())) for b in _BANDS)
    return f"{np.median(a):.3f} / {a.max():.2f} ({within} of {len(r)})"


def overlay_plot(wide: pd.DataFrame, models: list[str], row_key: str, path: Path, title: str):
    """Published, nominal and calibrated per metric; rows against ``row_key``'s value, or
    grouped bars when the rows are controllers (Tables 2, 3, 13)."""
    from npmdm_cli.report.figures.common import fixed_layout, save  # late: matplotlib

    plt = P._mpl()
    metrics = [m for m in METRIC_LABELS if m in set(wide["metric"])]
    fig, axes = plt.subplots(
        2,
        len(metrics),
        figsize=(5.2 * len(metrics) + 2.8, 6.6),
        squeeze=False,
        gridspec_kw={"height_ratios": [3.0, 1.5]},
    )
    styles = {
        models[0]: dict(ls=":", marker="x", ms=6, lw=1.0),
        models[-1]: dict(ls="-", marker="o", ms=5, lw=1.6),
    }
    as_lines = False
    has_band = f"low_{models[-1]}" in wide.columns
    try:
        for ax, low, metric in zip(axes[0], axes[1], metrics, strict=True):
            sub = wide[wide["metric"] == metric]
            lined = bool(row_key) and sub["row_value"].notna().any()
            if lined:
                sub = sub[sub["row_value"].notna()]
                _lines(ax, sub, models, styles, row_key)
                as_lines = True
            else:
                _bars(ax, sub, models)
            if has_band:
                _band(ax, sub, models[-1], row_key if lined else None)
            # the ratio strip: the model's cells over the x1.5 band, the others grey, hollow
            for m in [*models[1:], models[0]]:
                P._ratio_strip(
                    low,
                    sub.assign(simulated=sub[f"simulated_{m}"]),
                    row_key if lined else None,
                    tag=m,
                    faint=m != models[-1],
                )
            ax.set_ylabel(METRIC_LABELS[metric])
            ax.grid(True, which="major", alpha=0.35)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        band_h, band_l = axes[1, 0].get_legend_handles_labels()
        handles, labels = handles + band_h, labels + band_l
        legend = fig.legend(handles, labels, loc="outside right upper", fontsize="small")
        key = (
            f"thesis (hollow, dashed), {models[0]} (dotted, x), {models[-1]} (solid)"
            if as_lines
            else f"thesis (grey), {', '.join(models)} (coloured bars)"
        )  # the line styles only where rows are drawn as lines
        if has_band:
            how = "shaded" if as_lines else "error bars"
            cover = coverage_title(_cells(wide, models[-1]))
            key += f", band low..high of its members ({how})\n{cover}"
        fig.suptitle(f"{title}: {key}")
        fixed_layout(fig, axes, legend)  # as published.png: no layout engine, one draw
        path.parent.mkdir(parents=True, exist_ok=True)
    except BaseException:
        plt.close(fig)
        raise
    return save(fig, path)


def _cells(wide: pd.DataFrame, model: str) -> dict:
    """:func:`~npmdm_cli.published.bands.coverage` of the cells of ``wide``."""
    low, high = (pd.to_numeric(wide[f"{e}_{model}"], errors="coerce") for e in ("low", "high"))
    with np.errstate(divide="ignore", invalid="ignore"):
        width = np.where(low > 0, high / low, np.nan)
    return coverage(wide.assign(low=low, high=high, width=width))


def _band(ax, sub: pd.DataFrame, model: str, key: str | None) -> None:
    """The shaded band low..high of ``model`` per controller: behind the lines, or as
    error bars on the model's bars; the published markers are drawn again on top."""
    lo, hi = f"low_{model}", f"high_{model}"
    if key is None:
        first = sub.drop_duplicates("controller")
        xs = np.arange(len(first))
        width = 0.8 / 3  # the bars of nominal and model beside the thesis's (_bars)
        mid = first[f"simulated_{model}"].to_numpy(dtype=float)
        err = np.vstack(
            [mid - first[lo].to_numpy(dtype=float), first[hi].to_numpy(dtype=float) - mid]
        )
        ax.errorbar(xs - 0.4 + width * 2.5, mid, yerr=np.clip(err, 0, None), fmt="none",
                    ecolor="k", capsize=3, lw=1.0, label=f"{model} band")  # fmt: skip
        return
    _, scale = axis_quantity(key, list(sub["row_value"]))
    for i, (_, g) in enumerate(sub.groupby("controller", sort=False)):
        g = g.sort_values("row_value")
        x = g["row_value"].to_numpy(dtype=float) * scale
        ax.fill_between(x, g[lo].to_numpy(dtype=float), g[hi].to_numpy(dtype=float),
                        color=f"C{i}", alpha=0.18, lw=0, zorder=1)  # fmt: skip
        ax.plot(x, g["published"], "o", color=f"C{i}", mfc="none", zorder=4)


def _lines(ax, sub: pd.DataFrame, models: list[str], styles: dict, key: str) -> None:
    xlabel, scale = axis_quantity(key, list(sub["row_value"]))
    for i, (ctrl, g) in enumerate(sub.groupby("controller", sort=False)):
        g = g.sort_values("row_value")
        x = g["row_value"].to_numpy(dtype=float) * scale
        ax.plot(x, g["published"], "--o", color=f"C{i}", mfc="none", lw=0.9, label=f"{ctrl} thesis")
        for m in models:
            ax.plot(x, g[f"simulated_{m}"], color=f"C{i}", label=f"{ctrl} {m}", **styles[m])
    x = sub["row_value"].to_numpy(dtype=float) * scale
    if log_axis(x):
        ax.set_xscale("log")
        decade_ticks(ax.xaxis, x.min(), x.max())
    y = sub[["published", *(f"simulated_{m}" for m in models)]].to_numpy(dtype=float)
    y = y[np.isfinite(y) & (y > 0)]
    if y.size:
        ax.set_yscale("log")
        decade_ticks(ax.yaxis, y.min(), y.max())
    ax.set_xlabel(xlabel)


def _bars(ax, sub: pd.DataFrame, models: list[str]) -> None:
    first = sub.drop_duplicates("controller").set_index("controller")
    ctrls = list(first.index)
    xs = np.arange(len(ctrls))
    width = 0.8 / (1 + len(models))
    ax.bar(xs - 0.4 + width / 2, first["published"], width, label="thesis", color="0.7")
    for j, m in enumerate(models, start=1):
        ax.bar(xs - 0.4 + width * (j + 0.5), first[f"simulated_{m}"], width, label=m,
               color=f"C{j - 1}")  # fmt: skip
    ax.set_xticks(xs, ctrls, rotation=20, ha="right")
    ax.set_xlabel("controller")
    y = first[["published", *(f"simulated_{m}" for m in models)]].to_numpy(dtype=float)
    y = y[np.isfinite(y) & (y > 0)]
    if y.size and y.max() > LOG_SPAN * y.min():
        ax.set_yscale("log")


def overlay_tasks(models_dir: Path, models: list[str], row_keys: dict[int, str]) -> list[P.Task]:
    """One figure task per experiment of ``models/side_by_side.csv`` (cached by content)."""
    wide = pd.read_csv(models_dir / "side_by_side.csv", dtype={"row": str})
    tasks = []
    for name, g in wide.groupby("experiment", sort=False):
        key = next((row_keys[int(t)] for t in g["table"].unique() if int(t) in row_keys), "")
        path = models_dir / "plots" / f"{name}.png"
        tasks.append(
            P.Task([path], {"f": g.to_csv(), "m": models, "k": key}, overlay_plot,
                   (g, models, key, path, str(name)))
        )  # fmt: skip
    return tasks


def model_blocks(results_root: Path, model: str, row_keys: dict[int, str]) -> list[tuple]:
    """Report blocks of the nominal-vs-``model`` section (draws its figures first)."""
    d = Path(results_root) / "models"
    models = ["nominal", model]
    wide_path, claims_path = d / "side_by_side.csv", d / "claims_side_by_side.csv"
    if not wide_path.is_file():
        return [("p", f"No side-by-side results under `{d}`.")]
    tasks = overlay_tasks(d, models, row_keys)
    P.run_tasks(tasks)
    wide = pd.read_csv(wide_path, dtype={"row": str})
    rows = []
    for (table, metric), g in wide.groupby(["table", "metric"], sort=True):
        cells = [_span(g[f"ratio_{m}"]) for m in models]
        rows.append([str(table), metric_label(metric), str(len(g)), *cells])
    header = ["table", "metric", "cells"]
    header += [f"{m}: median / worst abs log10 ratio (within x1.25/x2)" for m in models]
    blocks: list[tuple] = [
        ("h", 2, f"Nominal and calibrated ({model}) side by side"),
        (
            "p",
            f"`models/side_by_side.csv`: every published cell with each model's simulated "
            f"value and ratio; `models/claims_side_by_side.csv`: the claims per model. "
            f"The calibrated runs are under `models/{model}/`.",
        ),  # fmt: skip
        ("table", header, rows, {"id": "models", "caption": "Per table: |log10 ratio|"}),
    ]
    blocks[1:1] = (
        _fit_blocks(d, model)
        + _not_judged_blocks(d, model)
        + _band_blocks(d / model / "bands.json", model)
    )
    if claims_path.is_file():
        claims = pd.read_csv(claims_path)
        # an ensemble has no claims of its own (they need traces): its members' are shown
        cm = [c.removeprefix("holds_") for c in claims.columns if c.startswith("holds_")]
        counts = [
            f"{m}: {'{} of {}'.format(*claims_held(claims, f'holds_{m}'))} hold two-sided"
            + claims_mark(d, m, claims, wide)
            for m in cm
        ]
        crow = []
        for r in claims.astype(object).where(claims.notna(), "").to_dict("records"):
            crow.append([r["claim"], str(r["published"]), r["criterion"],
                         *(f"{r[f'simulated_{m}']} ({_verdict(r[f'holds_{m}'], r.get(f'note_{m}', ''))})" for m in cm)])  # fmt: skip
        blocks.append(("table", ["claim", "published", "criterion", *cm], crow,
                       {"id": "model-claims", "caption": "Claims per model; " + ", ".join(counts)}))  # fmt: skip
    for t in tasks:
        blocks.append(("img", t.outputs[0], f"{t.outputs[0].stem}: thesis, nominal, {model}"))
    return blocks


def _fit_blocks(models_dir: Path, model: str) -> list[tuple]:
    """Which of the model's cells are a fit and what predicts (its ``fit.json``; an
    ensemble's: its members', :func:`npmdm_cli.published.judged.fit_records`)."""
    own = models_dir / model / "fit.json"
    docs = [json.loads(own.read_text())] if own.is_file() else fit_records(models_dir, model)
    texts = [_fit_text(doc, doc.get("name", model)) for doc in docs if doc.get("training")]
    if not texts:
        return []
    if own.is_file():
        return [("p", f"**Fit, not prediction.** {texts[0]}")]
    names = ", ".join(f"`{d.get('name', '?')}`" for d in docs)
    return [("p", f"**Fit, not prediction.** `{model}` is an ensemble of {names}: its central "
                  "value and band are computed from theirs, so it is a fit where they are. "
                  + " ".join(texts))]  # fmt: skip


def _fit_text(doc: dict, model: str) -> str:
    """One model's fit record in words: its training cells, then what predicts."""
    text = (
        f"`{model}` was fitted on "
        + "; ".join(f"`{t}`" for t in doc["training"])
        + ": its values in those tables and columns are a fit, not a prediction."
    )
    cv = doc.get("cross_validated") or {}
    if cv.get("scored_folds"):

        def f(key: str) -> str:
            s = cv.get(key) or {}
            return f"×{s['median_factor']:.2f}" if "median_factor" in s else "not scored"

        looked = ", ".join(cv.get("looked_at") or []) or "none"
        return text + (
            f" What predicts is its cross-validation by experiment (each experiment group "
            f"fitted on the others, scored on folds {', '.join(cv['scored_folds'])}; folds its "
            f"structure was formed on, not scored: {looked}): median factor off the "
            f"published cells, adaptive {f('adaptive')}, high-motion adaptive "
            f"{f('high_motion_adaptive')}, baseline {f('baseline')}."
        )
    text += (
        " Its other cells are predicted from the same experiments (a hold-out); it has no "
        "cross-validation by experiment."
    )
    looked = [str(t) for t in doc.get("looked_at_tables") or []]
    if looked:
        word = "Table" if len(looked) == 1 else "Tables"
        text += (
            f" Its structure was chosen after looking at {word} {table_list(looked)}: its "
            "cells there are no clean test of it."
        )
    return text


def _not_judged_blocks(models_dir: Path, model: str) -> list[tuple]:
    """The model's experiments left out of its verdicts, with why (as ``reproduce --model``
    prints them; an ensemble's: its members')."""
    bands = models_dir / model / "bands.json"
    members = json.loads(bands.read_text()).get("members") or [] if bands.is_file() else []
    whys = []
    for name in [model, *members]:
        root = models_dir / name
        dirs = sorted(p.parent for p in root.glob("*/manifest.json"))
        whys += left_out(root, dirs, expected_model=name).values() if dirs else []
    if not whys:
        return []
    return [("p", f"**Not judged under `{model}`:** " + "; ".join(whys) + ".")]


def _band_blocks(path: Path, model: str) -> list[tuple]:
    """The ensemble's coverage and median band width per group (``bands.json``)."""
    if not path.is_file():
        return []
    doc = json.loads(path.read_text())
    rule = doc.get("ensemble", {}).get("rule", "")
    rows = []
    for name, g in doc["groups"].items():
        if not g["n"]:
            continue
        width = "–" if g["median_width"] is None else f"x{g['median_width']:.2f}"
        rows.append([name, str(g["n"]), f"{g['inside']} ({100 * g['coverage']:.0f} %)",
                     width, str(g["no_band"])])  # fmt: skip
    files = f"(`models/{model}/band.csv`, `models/{model}/bands.json`)"
    if doc.get("kind") == "conformal":
        text = f"`{model}` carries a conformal band at {100 * doc['level']:.0f} % {files}. "
        text += _conformal_text(doc)
    else:
        text = (
            f"`{model}` is an ensemble of {', '.join(doc['members'])} ({rule}). Its value is "
            f"the geometric mean of theirs; each cell has the band low..high of the members' "
            f"values {files}. Coverage: the share of published cells inside their band, ends "
            f"included; a cell without a band is outside."
        )
    header = ["cells", "n", "inside (coverage)", "median band width high/low", "without band"]
    caption = "Prediction bands: " + coverage_title(doc["groups"])
    return [("p", text), ("table", header, rows, {"id": "bands", "caption": caption})]


def _pct(c: dict) -> str:
    return f"{c['inside']}/{c['n']} = {100 * c['coverage']:.0f} %"


def _conformal_text(doc: dict) -> str:
    """A cross-validated model's band (``bands.json``): the pooled half-widths it carries,
    the coverage of the leave-one-fold-out bands (overall and per fold), and the in-sample
    coverage of the table below, each number with what it was measured on."""
    q = ", ".join(f"{g} {times(v).replace('x/÷', '×/÷')}"
                  for g, v in (doc.get("halfwidth_log10") or {}).items())  # fmt: skip
    text = (
        f"Each cell is simulated ×/÷ 10^q, q per column group ({q}) from the "
        f"cross-validation's out-of-fold errors on folds "
        f"{', '.join(doc.get('scored_folds') or [])}, {POOLED}."
    )
    oof = (doc.get("out_of_fold") or {}).get("overall") or {}
    if oof.get("n"):
        text += (
            f" What was scored out of fold is {LEAVE_ONE_FOLD_OUT}: "
            f"{coverage_title(doc['out_of_fold'])}"
        )
        per_fold = doc.get("per_fold")
        text += (
            "; per fold (q its cells got, cells inside) "
            + "; ".join(fold_band_lines(per_fold)).replace("x/÷", "×/÷")
            + "."
            if per_fold
            else "; per fold: not recorded."
        )
    else:
        text += " Out of fold: not recorded."
    ins = (doc.get("groups") or {}).get("overall") or {}
    if ins.get("n"):
        high = doc["groups"].get("high-motion adaptive") or {}
        text += (
            f" The table below is in-sample (the model was fitted on these cells, banded "
            f"with the pooled q; overall: the machine tables' adaptive and baseline "
            f"columns, as out of fold): coverage {_pct(ins)}"
            + (f" (high-motion adaptive {_pct(high)})" if high.get("n") else "")
        )
        if oof.get("n"):
            a, b = ins["coverage"], oof["coverage"]
            rel = "below" if a < b else "above" if a > b else "equal to"
            text += f", {rel} the {100 * b:.0f} % out of fold"
        text += "."
    return text


def _verdict(holds, note: str = "") -> str:
    """The claim's verdict; not judged: with the reason (its ``note``); evaluated, with what
    its simulation shows (a computed claim's note)."""
    v = verdict(holds if holds != "" else None, note)
    if v == "not judged":
        return note
    return f"{v}; {note}" if note and v != "not run" else v
