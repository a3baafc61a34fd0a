"""``npmdm reproduce``: run the catalogue of published experiments, report, check claims.

Runs every config of :data:`CATALOGUE` (finished runs are reused from their records), writes
each experiment's tables and ``comparison.csv``, gathers them in
``results/reproduction.csv``, evaluates the thesis's claims into ``results/claims.csv`` and
writes ``results/report.md`` / ``report.html``. With ``check`` it compares against the
committed expectation in ``configs/expected/``: every simulated cell within
:data:`CHECK_RTOL` of its expected value and every claim's verdict unchanged; any
difference is a regression (exit code 1).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.report.pages import report_all, report_experiment
from npmdm_cli.study.experiment import build_runs, run_experiment
from npmdm_cli.thesis.claims import write_claims
from npmdm_cli.thesis.compare import parse_tables

#: The published experiments, in the thesis's order (config stems under configs/).
CATALOGUE: tuple[str, ...] = (
    "table02_sine_sim",
    "table03_noise_sim",
    "table13_unknown_input_sim",
    "sine_sweep",
    "table06_07_sine_frequency_100nm",
    "table08_09_sine_frequency_1mm",
    "table14_15_sine_amplitudes",
    "table16_17_double_steps",
    "table16_17_multi_step",
    "table18_19_velocity_sweep",
    "reduced_sine_5mm",
    "reduced_step_5mm_s",
    "weight_drift",
    "snr_dob_fig60",
)
#: Relative tolerance of ``--check`` on each simulated value (the runs are deterministic;
#: the margin absorbs floating-point differences between machines and library versions).
CHECK_RTOL = 0.01
KEY = ["table", "row", "controller", "metric"]


def select(configs_dir: Path, only: list[int] | None) -> list[Path]:
    """Catalogue configs that exist, restricted to those reproducing ``only`` tables."""
    from npmdm_cli.config.loader import load_yaml

    chosen = []
    for stem in CATALOGUE:
        path = configs_dir / f"{stem}.yaml"
        if not path.exists():
            continue
        if only:
            raw, _ = load_yaml(path)
            if not set(parse_tables(raw.get("table"))) & set(only):
                continue
        chosen.append(path)
    return chosen


def gather(results_root: Path, names: list[str]) -> pd.DataFrame:
    frames = []
    for name in names:
        path = results_root / name / "comparison.csv"
        if path.exists() and path.stat().st_size:
            f = pd.read_csv(path, dtype={"row": str})
            if len(f):
                f.insert(0, "experiment", name)
                frames.append(f)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def check(results_root: Path, expected_dir: Path, reproduced: pd.DataFrame) -> list[str]:
    """Differences from the committed expectation (empty list: no regression)."""
    problems: list[str] = []
    exp_path = expected_dir / "reproduction.csv"
    if exp_path.exists() and len(reproduced):
        exp = pd.read_csv(exp_path, dtype={"row": str})
        exp = exp[exp["experiment"].isin(reproduced["experiment"].unique())]
        # extra swept columns (a sensitivity study) tell apart runs that meet one published cell
        extra = [
            c
            for c in exp.columns
            if c in reproduced.columns and c not in ("published", "simulated", "ratio", *KEY)
        ]
        extra = [c for c in extra if c not in ("experiment", "row_value")]
        on = ["experiment", *KEY, *extra]
        merged = exp.merge(reproduced, on=on, how="left", suffixes=("_exp", ""))
        for _, r in merged.iterrows():
            a, b = r["simulated_exp"], r["simulated"]
            if not np.isfinite(b) or abs(b - a) > CHECK_RTOL * abs(a):
                problems.append(
                    f"{r['experiment']}: table {r['table']} {r['row']} {r['controller']} "
                    f"{r['metric']}: {b:.6g} (expected {a:.6g} +- {CHECK_RTOL:.0%})"
                )
    claims_exp = expected_dir / "claims.csv"
    claims_now = results_root / "claims.csv"
    if claims_exp.exists() and claims_now.exists():

        def verdicts(path: Path) -> dict[str, str]:
            holds = pd.read_csv(path).set_index("claim")["holds"]
            return {k: (str(v) if pd.notna(v) else "nan") for k, v in holds.items()}

        e, n = verdicts(claims_exp), verdicts(claims_now)
        for claim, verdict in e.items():
            got = n.get(claim, "missing")
            if got == "nan" or verdict == "nan":
                continue  # not evaluated in this (partial) reproduction
            if got != verdict:
                problems.append(f"claim changed: {claim!r}: holds={got} (expected {verdict})")
    return problems


def reproduce(
    configs_dir: Path,
    results_root: Path,
    *,
    only: list[int] | None = None,
    jobs: int = 1,
    do_check: bool = False,
    update_expected: bool = False,
    expected_dir: Path | None = None,
    echo: Callable[[str], None] = print,
    model: str | None = None,
) -> int:
    """Run, report and (optionally) check the catalogue; returns the exit code.

    ``model``: also run the catalogue on that calibrated overlay (configs/machine/), beside
    the nominal (:mod:`npmdm_cli.calibration.models`).
    """
    if model is not None:
        from npmdm_cli.calibration.output import resolve_overlay

        resolve_overlay(model, configs_dir)  # an unknown model fails before any run
    expected_dir = expected_dir or configs_dir / "expected"
    paths = select(configs_dir, only)
    if not paths:
        echo(f"npmdm: no catalogue config in {configs_dir} matches --only {only}")
        return 2
    names = []
    failed = 0
    for path in paths:
        raw, base, runs, name = build_runs(path, None)
        frame, manifest = run_experiment(
            path, runs, raw, base, name, results_root / name, jobs=jobs
        )
        report_experiment(results_root / name)
        failed += manifest["n_failed"]
        names.append(name)
        echo(
            f"{name}: {len(runs)} runs ({manifest['n_computed']} computed, "
            f"{manifest['n_failed']} failed) in {manifest['wall_s']:.1f} s"
        )
    reproduced = gather(results_root, names)
    reproduced.to_csv(results_root / "reproduction.csv", index=False, float_format="%.6g")
    write_claims(results_root)
    report_all(results_root)
    echo(
        f"-> {results_root / 'reproduction.csv'}, {results_root / 'claims.csv'}, {results_root / 'report.html'}"
    )
    if model is not None:
        from npmdm_cli.calibration.models import reproduce_model

        failed += reproduce_model(model, paths, configs_dir, results_root, jobs=jobs, echo=echo)
    if update_expected:
        expected_dir.mkdir(parents=True, exist_ok=True)
        reproduced.to_csv(expected_dir / "reproduction.csv", index=False, float_format="%.8g")
        pd.read_csv(results_root / "claims.csv").to_csv(expected_dir / "claims.csv", index=False)
        echo(f"expectation written to {expected_dir}")
    if do_check:
        problems = check(results_root, expected_dir, reproduced)
        for p in problems:
            echo(f"regression: {p}")
        if problems:
            return 1
        echo(f"check: no regression against {expected_dir} (rtol {CHECK_RTOL:.0%})")
    return 1 if failed else 0
