"""Baseline against tuned: per scenario set (training, held-out) and per model.

:func:`compare` runs the baseline (the controller as the tuning config gives it: Table
12's gains) and the best point on every training and held-out case in one batch.
:func:`write_report` writes ``comparison.csv`` (one row per scenario, model and metric:
the geometric mean over its rows of baseline and tuned, their ratio, the largest
saturation fraction and the failed runs) and ``tune.md``: the same per set and model, and,
where a scenario's experiment reproduces a published table, the verdicts of baseline and
tuned against the published cells with the bars of ``npmdm reproduce``
(:mod:`npmdm_cli.published.verdicts`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.calibration.plans import locate
from npmdm_cli.calibration.protocol import published_cells
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.published import verdicts as V
from npmdm_cli.published.compare import parse_tables
from npmdm_cli.tuning.config import TuningConfig
from npmdm_cli.tuning.evaluator import SATURATION, TuneEvaluator, case_runs

METRICS = ("rmse_nm", "max_error_nm")
GROUPS = ("training", "held_out")


def compare(ev: TuneEvaluator) -> pd.DataFrame:
    """Per-run rows of baseline and tuned on training and held-out (column ``point``),
    with ``published_<metric>`` where a published cell matches the run."""
    base, tuned = ev.simulate_many([None, dict(ev.best.values or {})], GROUPS)
    pub = _published(ev)
    frames = []
    for point, rows in (("baseline", base), ("tuned", tuned)):
        rows = rows.assign(point=point)
        for m in METRICS:
            rows[f"published_{m}"] = [
                pub.get((g, s, mo, r, m), np.nan)
                for g, s, mo, r in zip(rows["group"], rows["scenario"], rows["model"],
                                       rows["row"], strict=True)
            ]  # fmt: skip
        frames.append(rows)
    return pd.concat(frames, ignore_index=True)


def _published(ev: TuneEvaluator) -> dict[tuple, float]:
    """``(group, scenario, model, row, metric) -> published value`` of the tuned preset."""
    preset = ev.cfg.preset()
    cells = None
    out: dict[tuple, float] = {}
    for c in ev.cases:
        tables = parse_tables(c.raw.get("table"))
        if c.group not in GROUPS or not tables:
            continue
        cells = published_cells() if cells is None else cells
        mine = cells[cells["table"].isin(tables) & (cells["controller"] == preset)]
        if mine.empty:
            continue
        try:
            runs = case_runs(c, ev.base, {})
            where = locate(runs, tables)
        except ConfigError:
            continue
        for _, cell in mine.iterrows():
            key = (int(cell["table"]), str(cell["row_label"]), preset, cell["metric"])
            if key in where:
                i = where[key]
                row = c.rows[i] if c.rows else i
                out[(c.group, c.label, c.model, row, cell["metric"])] = float(cell["value"])
    return out


def _gmean(x: pd.Series) -> float:
    v = pd.to_numeric(x, errors="coerce").to_numpy(dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    return float(np.exp(np.mean(np.log(v)))) if v.size else float("nan")


def table(frame: pd.DataFrame) -> pd.DataFrame:
    """comparison.csv: per group, scenario, model and metric, baseline and tuned."""
    rows = []
    for (g, s, m), d in frame.groupby(["group", "scenario", "model"], sort=False):
        b, t = d[d["point"] == "baseline"], d[d["point"] == "tuned"]
        for metric in METRICS:
            bv, tv = _gmean(b[metric]), _gmean(t[metric])
            rows.append({
                "group": g, "scenario": s, "model": m, "metric": metric, "runs": len(t),
                "baseline": bv, "tuned": tv, "ratio": tv / bv if bv else float("nan"),
                "baseline_saturation": pd.to_numeric(b[SATURATION], errors="coerce").max(),
                "tuned_saturation": pd.to_numeric(t[SATURATION], errors="coerce").max(),
                "baseline_failed": int((b["status"] != "ok").sum()),
                "tuned_failed": int((t["status"] != "ok").sum()),
            })  # fmt: skip
    return pd.DataFrame(rows)


def verdicts(frame: pd.DataFrame) -> list[dict]:
    """Per group, model and point, the verdict of the runs that have a published cell."""
    out = []
    for (g, m, p), d in frame.groupby(["group", "model", "point"], sort=False):
        ratios = []
        for metric in METRICS:
            pub = d[f"published_{metric}"].to_numpy(dtype=float)
            sim = pd.to_numeric(d[metric], errors="coerce").to_numpy(dtype=float)
            ok = np.isfinite(pub)
            ratios.extend(sim[ok] / pub[ok])
        if ratios:
            out.append({"group": g, "model": m, "point": p, **V.judge(np.array(ratios))})
    return out


def _fmt(x: float) -> str:
    return "-" if not np.isfinite(x) else f"{x:.4g}"


def write_report(cfg: TuningConfig, frame: pd.DataFrame, out_dir: Path) -> tuple[dict, list[str]]:
    """comparison.csv and tune.md; returns (scores for the overlay, lines to print)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    tab = table(frame)
    tab.to_csv(out_dir / "comparison.csv", index=False)
    scores: dict = {}
    lines = [f"{cfg.name}: baseline (the config's {cfg.preset()}) against tuned, geometric "
             "mean over each scenario's rows"]  # fmt: skip
    head = f"  {'set':<9} {'model':<12} {'metric':<13} {'baseline':>9} {'tuned':>9} {'ratio':>7}"
    lines.append(head)
    for (g, m, metric), d in tab.groupby(["group", "model", "metric"], sort=False):
        b, t = _gmean(d["baseline"]), _gmean(d["tuned"])
        r = t / b if b else float("nan")
        scores.setdefault(g, {}).setdefault(m, {})[metric] = {
            "baseline": b, "tuned": t, "ratio": r,
            "tuned_failed": int(d["tuned_failed"].sum()),
        }  # fmt: skip
        lines.append(f"  {g:<9} {m:<12} {metric:<13} {_fmt(b):>9} {_fmt(t):>9} {_fmt(r):>7}")
    vs = verdicts(frame)
    if vs:
        lines.append(f"  against the published cells (verdict bars: {V.bars_text()}):")
        for v in vs:
            lines.append(
                f"  {v['group']:<9} {v['model']:<12} {v['point']:<8} {v['cells']:>3} cells  "
                f"median x{_fmt(v['median_ratio'])}  {v['verdict']} ({v['bar']})"
            )
            scores.setdefault("verdicts", []).append(
                {k: v[k] for k in ("group", "model", "point", "cells", "verdict")}
            )
    md = [f"# Tuning {cfg.name}", "", "Per scenario (geometric mean over its rows):", "",
          "| set | scenario | model | metric | baseline | tuned | tuned/baseline | "
          "saturation (b/t) | failed (b/t) |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for _, r in tab.iterrows():
        md.append(
            f"| {r['group']} | {r['scenario']} | {r['model']} | {r['metric']} | "
            f"{_fmt(r['baseline'])} | {_fmt(r['tuned'])} | {_fmt(r['ratio'])} | "
            f"{_fmt(r['baseline_saturation'])}/{_fmt(r['tuned_saturation'])} | "
            f"{r['baseline_failed']}/{r['tuned_failed']} |"
        )
    md += ["", "Summary:", "", "```", *lines, "```", ""]
    (out_dir / "tune.md").write_text("\n".join(md))
    return scores, lines
