"""The index page of a results folder (``npmdm report``) and of ``npmdm reproduce``.

It opens with the reproduction table (published, simulated, ratio, per thesis table) and the
thesis's claims with their verdicts, then one section per experiment: its thesis-layout
tables, headline ratios, plots and provenance (blocks of :mod:`npmdm_cli.report.render`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.analysis.labels import metric_label
from npmdm_cli.published import verdicts as V
from npmdm_cli.published.compare import COLUMNS as COMPARISON_COLUMNS
from npmdm_cli.published.evaluation import verdict
from npmdm_cli.published.judged import fit_records, fitted_text, in_sample_mark, not_judged
from npmdm_cli.report import stamp
from npmdm_cli.report.experiment_page import (
    comparison_table,
    config_info,
    headline,
    provenance,
    ratio_span,
    read_comparison,
    thesis_tables,
)
from npmdm_cli.report.tables import window_text

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

__all__ = ["index_blocks", "index_page", "provenance_mark", "provenances"]


def _tables_text(tables: list[int]) -> str:
    return ", ".join(str(t) for t in tables) if tables else "none"


def left_out_block(left_out: dict[str, str]) -> list[tuple]:
    """The experiments the verdict leaves out, one line each ("not judged: ...")."""
    if not left_out:
        return []
    lines = [f"not judged: {why}" for why in left_out.values()]
    return [
        ("p", "Left out of the verdict and the claims (their set-up is not the catalogue's):"),
        ("ul", lines),
    ]


def verdict_blocks(
    nominal: pd.DataFrame | None,
    model: tuple[str, pd.DataFrame] | None = None,
    left_out: dict[str, str] | None = None,
    fit: list[dict] | None = None,
) -> list:
    """The first screen: which tables reproduce, under the nominal simulation and a model.

    ``nominal`` is the comparison of every judged experiment (``table, metric, ratio`` ...;
    None: none is judged); ``model`` the name and comparison of a machine model's runs
    (``reproduce --model``); ``left_out`` experiment -> why it is not judged
    (:func:`npmdm_cli.published.judged.not_judged`), listed apart; ``fit`` the model's fit
    records (:func:`npmdm_cli.published.judged.fit_records`): each sentence under the model
    carries the in-sample mark of its tables (:func:`~npmdm_cli.published.judged.in_sample_mark`)
    and the model is described by what it was fitted on. One row per table and metric with
    the fractions within x1.25 / x1.5 / x2 beside the median, the verdict and its bar
    (:mod:`npmdm_cli.published.verdicts`), then one sentence per verdict naming the tables.
    """
    if nominal is None:
        return [
            ("h", 2, "Verdict: which published tables this simulation reproduces"),
            ("p", "No experiment here is judged against the published tables."),
            *left_out_block(left_out or {}),
        ]
    nom = V.table_verdicts(nominal)
    runs = [("nominal", nom)]
    if model is not None:
        runs.append((model[0], V.table_verdicts(model[1])))
    levels = {name: V.table_level(t) for name, t in runs}

    def mark(name: str, tables: list) -> str:
        return "" if model is None or name == "nominal" else in_sample_mark(fit, model[1], tables)

    lines = []
    for name, level in levels.items():
        under = "the nominal simulation" if name == "nominal" else f"the model {name}"
        for verdict_word in (V.REPRODUCED, V.PARTLY, V.NOT_REPRODUCED):
            tables = [t for t, v in level.items() if v == verdict_word]
            lines.append(
                f"{verdict_word.capitalize()} under {under}: Tables {_tables_text(tables)}"
                + mark(name, tables)
            )
    blocks: list[tuple] = [
        ("h", 2, "Verdict: which published tables this simulation reproduces"),
        ("p", f"Bars, fixed before any result was looked at: {V.bars_text()}."),
        ("p", _models_text(model[0] if model is not None else None, fit)),
    ]
    if model is not None:
        ov = V.overview(levels["nominal"], levels[model[0]])
        lines += [
            f"reproduced under the nominal simulation: Tables {_tables_text(ov['nominal'])}",
            f"reproduced under {model[0]}: Tables {_tables_text(ov['model'])}"
            + mark(model[0], ov["model"]),
            f"reproduced under neither: Tables {_tables_text(sorted(ov['partly'] + ov['neither']))}",
        ]
    blocks.append(("ul", lines))
    blocks.extend(left_out_block(left_out or {}))
    header = ["table", "metric", "cells"]
    for name, _ in runs:
        header += [f"{name}: median ratio", f"{name}: within x1.25 / x1.5 / x2", f"{name}: verdict"]
    by = {name: t.set_index(["table", "metric"]) for name, t in runs}
    rows = []
    for key in nom.set_index(["table", "metric"]).index:
        row = [str(key[0]), metric_label(key[1]), str(int(by["nominal"].loc[key, "cells"]))]
        for name, _ in runs:
            if key not in by[name].index:
                row += ["–", "–", V.NOT_RUN]
                continue
            r = by[name].loc[key]
            fr = " / ".join(V.percent(r[f"within_x{f:g}"]) for f in V.FACTORS)
            med = "–" if not np.isfinite(r["median_ratio"]) else f"{r['median_ratio']:.3g}"
            row += [med, fr, r["verdict"]]
        rows.append(row)
    caption = (
        "Verdict per table; each experiment over its own metric window (its section states it)"
    )
    blocks.append(("table", header, rows, {"id": "verdicts", "caption": caption}))
    return blocks


def _models_text(model: str | None, fit: list[dict] | None) -> str:
    """What the nominal simulation is, and what the machine model adds (as its record says)."""
    text = (
        "The nominal simulation is the thesis's model as printed (Tables 1, 10-12, no "
        "machine model); a machine model (`npmdm models`, `npmdm reproduce --model NAME`) "
    )
    if model is None:
        return text + "adds values fitted to published machine cells (its record says which)."
    on = fitted_text(fit or [])
    if not on:
        return text + f"adds values fitted to published cells (`{model}` records none)."
    return text + f"adds values fitted to published cells: `{model}` was fitted on {on}."


def _reproduction_blocks(frames: dict[str, pd.DataFrame], left_out: bool = False) -> list[tuple]:
    """The reproduction table (per thesis table and metric), then every cell per table;
    ``left_out``: some experiments were not judged (the verdict lists them)."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    if not frames:
        if left_out:
            return [("p", "No experiment here is judged (the verdict says why).")]
        return [("p", "No experiment here names a thesis table (config key `table`).")]
    every = pd.concat([f.assign(experiment=n) for n, f in frames.items()], ignore_index=True)
    rows = []
    for (table, metric), g in every.groupby(["table", "metric"], sort=True):
        pub, sim = g["published"].astype(float), g["simulated"].astype(float)
        rows.append(
            [
                str(table),
                metric_label(metric),
                ", ".join(dict.fromkeys(g["experiment"])),
                f"{int(sim.notna().sum())}/{len(g)}",
                f"{pub.median():.4g}",
                f"{sim.median():.4g}" if sim.notna().any() else "–",
                ratio_span(g["ratio"]),
                V.judge(g["ratio"].to_numpy(dtype=float))["verdict"],
            ]
        )
    header = ["table", "metric", "experiment", "cells", "published (median, nm)"]
    header += ["simulated (median, nm)", "ratio simulated / published: median (range, n)"]
    header += ["verdict"]
    blocks: list[tuple] = [
        (
            "table",
            header,
            rows,
            {
                "id": "reproduction",
                "caption": "Reproduction per table; each experiment over its own metric "
                "window (its page states it; default t from min(1 s, duration/2) to the end)",
            },
        )
    ]
    for table, g in every.groupby("table", sort=True):
        blocks.append(("open", f"Table {table}: every cell ({len(g)})", False))
        cols = [*COMPARISON_COLUMNS, *(["row_value"] if "row_value" in g else [])]
        caption = "each experiment over its own metric window (its section states it)"
        blocks.append(("table", *comparison_table(g[cols]), {"caption": caption}))
        blocks.append(("close",))
    return blocks


def _claims_blocks(claims: pd.DataFrame) -> list[tuple]:
    """The claims table with each verdict (two-sided) beside the one-sided 'at least'
    criterion's (the text's bar alone), and the count evaluated and holding."""
    header = ["claim", "source", "published", "simulated", "criterion", "verdict"]
    header += ["one-sided 'at least'", "note"]
    rows = []
    claims = claims.astype(object).where(claims.notna(), "")
    for r in claims.itertuples(index=False):
        v = verdict(r.holds if r.holds != "" else None, r.note)
        old = getattr(r, "at_least", r.holds)
        old = verdict(old if old != "" else None, r.note)
        rows.append(
            [r.claim, r.source, str(r.published), str(r.simulated), r.criterion, v, old, r.note]
        )
    n_run = sum(row[5] not in ("not run", "not judged") for row in rows)
    n_hold = sum(row[5] == "holds" for row in rows)
    caption = f"{n_run} of {len(rows)} claims evaluated, {n_hold} hold"
    return [("table", header, rows, {"id": "claims", "caption": caption})]


def provenance_mark(i: int) -> str:
    """The placeholder of the provenance line of the ``i``-th experiment of the page."""
    return f"\x00provenance {i}\x00"


def provenances(dirs: list[Path]) -> dict[str, str]:
    """Placeholder -> provenance line of each experiment (from its current manifest)."""
    return {
        provenance_mark(i): provenance(json.loads((d / "manifest.json").read_text()))
        for i, d in enumerate(dirs)
    }


def index_page(
    results_root: Path,
    dirs: list[Path],
    claims: pd.DataFrame,
    title: str,
    model: tuple[str, pd.DataFrame] | None = None,
    catalogue: Path | None = None,
) -> tuple[str, list[tuple]]:
    """The index page ``(title, blocks)``: verdicts, reproduction, claims, then each of
    ``dirs``; ``model`` (a name and its comparison) adds its verdicts beside the nominal;
    ``catalogue`` as :func:`index_blocks`."""
    title, blocks = index_blocks(results_root, dirs, claims, title, model, catalogue)
    frozen = stamp.freeze(blocks, results_root)
    return title, stamp.thaw(frozen, results_root, provenances(dirs))


def index_blocks(
    results_root: Path,
    dirs: list[Path],
    claims: pd.DataFrame,
    title: str,
    model: tuple[str, pd.DataFrame] | None = None,
    catalogue: Path | None = None,
) -> tuple[str, list[tuple]]:
    """:func:`index_page` with each experiment's provenance line a placeholder
    (:func:`provenance_mark`): the only text of the page that changes at every call.

    An experiment that :func:`~npmdm_cli.published.judged.not_judged` leaves out (``--set``
    overrides, a machine model, a config other than the ``catalogue`` folder's) keeps its
    section but enters neither the verdict nor the reproduction table; both list it apart.
    """
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    summary_rows, sections, frames, left_out = [], [], {}, {}
    for i, d in enumerate(dirs):
        manifest = json.loads((d / "manifest.json").read_text())
        runs = pd.read_csv(d / "runs.csv", dtype={"status": str})
        name = str(manifest.get("experiment", d.name))
        rel = d.relative_to(results_root).as_posix()
        description, table = config_info(manifest)
        n_failed = int((runs["status"] != "ok").sum())
        summary_rows.append([name, description or "", table or "–", str(len(runs)), str(n_failed)])
        sec: list[tuple] = [("h", 2, name)]
        if description:
            sec.append(("p", description))
        sec.append(
            ("links", [(f"full report of {name}", f"{rel}/report.md", f"{rel}/report.html")])
        )
        facts = [f"Runs: {len(runs)}, failed: {n_failed}", f"Provenance: {provenance_mark(i)}"]
        facts.append(window_text(manifest))
        if table:
            facts.insert(0, f"Reproduces thesis Table {table}")
        sec.append(("ul", facts))
        why = not_judged(manifest, catalogue)
        if why is not None:
            facts.insert(0, f"Not judged: {why}")
            left_out[rel] = why
        comparison = read_comparison(d)
        if comparison is not None:
            if why is None:
                frames[name] = comparison
            sec.extend(thesis_tables(d, window_text(manifest)))
            sec.append(("p", "Headline: ratio simulated / published (`comparison.csv`)"))
            sec.append(("table", *headline(comparison), {"caption": window_text(manifest)}))
        window = window_text(manifest)
        for png, alt in (
            ("published.png", "simulated vs thesis"),
            ("errors.png", "max error and RMSE"),
        ):
            if (d / "plots" / png).is_file():
                sec.append(("img", d / "plots" / png, f"{name}: {alt}; {window}"))
        scenarios = _trace_scenarios(d, manifest)
        if scenarios:
            slug, label = scenarios[0]
            first = d / "plots" / "traces" / slug / "error.png"
            if first.is_file():
                sec.append(("img", first, f"{name}, {label}: tracking error e(t); {window}"))
        sections.extend(sec)
    blocks: list[tuple] = [
        ("h", 1, "npmdm results" if title == "npmdm results" else title),
        ("p", f"{len(dirs)} experiment{'' if len(dirs) == 1 else 's'} under `{results_root}`."),
        *(
            verdict_blocks(
                pd.concat(list(frames.values()), ignore_index=True) if frames else None,
                model,
                left_out,
                fit_records(Path(results_root) / "models", model[0]) if model else None,
            )
            if frames or left_out
            else []
        ),
        ("h", 2, "Reproduction: simulated against published"),
        *_reproduction_blocks(frames, bool(left_out)),
        ("h", 2, "The thesis's claims"),
        *_claims_blocks(claims),
        ("h", 2, "Experiments"),
        ("table", ["experiment", "description", "thesis table", "runs", "failed"], summary_rows),
        *sections,
    ]
    return title, blocks


def _trace_scenarios(d: Path, manifest: dict) -> list[tuple[str, str]]:
    """``(slug, label)`` of the trace scenarios of ``d``: from its stamp when it is fresh,
    else from :func:`npmdm_cli.report.traces.trace_scenarios` (which imports matplotlib)."""
    if not (d / "traces").is_dir():
        return []
    cached = stamp.scenarios(d, manifest)
    if cached is not None:
        return cached
    from npmdm_cli.report.traces import trace_scenarios  # late: pandas, matplotlib

    return [(sc.slug, sc.label) for sc in trace_scenarios(d)]
