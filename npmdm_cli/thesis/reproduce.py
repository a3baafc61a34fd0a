"""``npmdm reproduce``: run the catalogue of published experiments, report, check claims.

Runs every config of :data:`CATALOGUE` (finished runs are reused from their records) from
the catalogue shipped with the package (:func:`catalogue_dir`, so it works from any
directory), each into ``<results>/<experiment>/`` with its tables and ``comparison.csv``;
gathers them in ``<results>/reproduction.csv``, evaluates the thesis's claims into
``<results>/claims.csv`` and writes the catalogue report ``<results>/report.md`` /
``report.html``: reproduction table and claims first, then one section per catalogue
experiment (never other experiments that happen to be under the same folder). The default
results folder is ``results/reproduction`` (:data:`DEFAULT_RESULTS`), apart from the
scratch experiments of ``npmdm run``. With ``check`` it compares against the committed
expectation (``catalogue/expected/``, linked as ``configs/expected/``): every simulated
cell within :data:`CHECK_RTOL` of its expected value and every claim's verdict unchanged;
any difference is a regression (exit code 1).
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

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
DEFAULT_RESULTS = Path("results") / "reproduction"
"""Where ``npmdm reproduce`` writes unless given ``--results``."""


class CatalogueError(ValueError):
    """A usage problem with the catalogue (missing folder, no config for a table)."""


def catalogue_dir() -> Path:
    """The catalogue configs shipped with the package (``npmdm_cli/thesis/catalogue``)."""
    return Path(str(resources.files("npmdm_cli.thesis") / "catalogue"))


def catalogue_tables(
    configs_dir: Path, loaded: dict[Path, tuple[dict, dict]] | None = None
) -> dict[str, list[int]]:
    """Catalogue stem -> the thesis tables its config reproduces (configs that exist).

    ``loaded``, if given, receives ``load_yaml(path)`` of each config read, so the run
    does not parse the YAML a second time.
    """
    from npmdm_cli.config.loader import load_yaml
    from npmdm_cli.thesis.compare import parse_tables

    out = {}
    for stem in CATALOGUE:
        path = configs_dir / f"{stem}.yaml"
        if path.is_file():
            raw, lines = load_yaml(path)
            if loaded is not None:
                loaded[path] = (raw, lines)
            out[stem] = parse_tables(raw.get("table") if isinstance(raw, dict) else None)
    return out


def select(
    configs_dir: Path,
    only: list[int] | None,
    loaded: dict[Path, tuple[dict, dict]] | None = None,
) -> list[Path]:
    """Catalogue configs that exist, restricted to those reproducing ``only`` tables.

    ``loaded`` receives the parsed configs (see :func:`catalogue_tables`).

    Raises
    ------
    CatalogueError
        If ``configs_dir`` is not a folder, holds no catalogue config, or ``only`` names
        a table no catalogue config reproduces (the message lists the valid tables).
    """
    configs_dir = Path(configs_dir)
    if not configs_dir.is_dir():
        raise CatalogueError(f"--configs {configs_dir}: no such folder")
    tables = catalogue_tables(configs_dir, loaded)
    if not tables:
        raise CatalogueError(
            f"--configs {configs_dir}: holds none of the catalogue configs "
            f"({', '.join(f'{s}.yaml' for s in CATALOGUE[:3])}, ...)"
        )
    valid = sorted({t for ts in tables.values() for t in ts})
    unknown = sorted(set(only or []) - set(valid))
    if unknown:
        raise CatalogueError(
            f"--only: no catalogue config reproduces table(s) {', '.join(map(str, unknown))}; "
            f"valid tables: {', '.join(map(str, valid))}"
        )
    return [
        configs_dir / f"{stem}.yaml"
        for stem, ts in tables.items()
        if not only or set(ts) & set(only)
    ]


def gather(results_root: Path, names: list[str]) -> pd.DataFrame:
    """The ``comparison.csv`` of each experiment in ``names``, one frame with "experiment"."""
    import pandas as pd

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
    import numpy as np
    import pandas as pd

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


def summary_rows(reproduced: pd.DataFrame) -> list[str]:
    """Per table and metric: cells reproduced and the ratio simulated / published."""
    import numpy as np

    lines = []
    if reproduced.empty:
        return lines
    for (table, metric), g in reproduced.groupby(["table", "metric"], sort=True):
        r = g["ratio"].to_numpy(dtype=float)
        r = r[np.isfinite(r)]
        span = f"median {np.median(r):.3g}, {r.min():.3g}-{r.max():.3g}" if r.size else "-"
        lines.append(f"  Table {table:>2} {metric:<13} {len(g):>3} cells  ratio {span}")
    return lines


def comparison_rows(reproduced: pd.DataFrame) -> list[str]:
    """Every published-vs-simulated row as a fixed-width line (header first)."""
    if reproduced.empty:
        return []
    lines = [
        f"  {'table':>5}  {'row':<12} {'controller':<17} {'metric':<13} "
        f"{'published':>10} {'simulated':>10} {'ratio':>6}"
    ]
    for r in reproduced.itertuples(index=False):
        lines.append(
            f"  {r.table:>5}  {str(r.row):<12} {str(r.controller):<17} {r.metric:<13} "
            f"{r.published:>10.4g} {r.simulated:>10.4g} {r.ratio:>6.2f}"
        )
    return lines


def claim_rows(claims: pd.DataFrame) -> list[str]:
    """One line per claim: verdict, then the claim (and why it was not run)."""
    from npmdm_cli.thesis.claims import verdict

    lines = []
    for r in claims.itertuples(index=False):
        v = verdict(r.holds)
        note = f" ({r.note})" if v == "not run" and r.note else ""
        lines.append(f"  {v:<13} {r.claim}{note}")
    return lines


def _folder(path: Path, loaded: dict[Path, tuple[dict, dict]] | None) -> str:
    """The experiment folder of a catalogue config, as load_config names it: "name", else
    the file's stem."""
    parsed = (loaded or {}).get(path)
    named = parsed[0].get("name") if parsed is not None and isinstance(parsed[0], dict) else None
    return named if isinstance(named, str) else path.stem


def _run_catalogue(
    paths: list[Path],
    results_root: Path,
    jobs: int,
    echo: Callable[[str], None],
    progress: Callable | None,
    loaded: dict[Path, tuple[dict, dict]] | None = None,
    after_runs: Callable[[], Any] | None = None,
) -> tuple[list[str], int]:
    """Run (or reuse) and report each catalogue config; the experiment names and failures.

    ``loaded`` holds configs already parsed by :func:`select`. The git provenance is read
    once for the whole catalogue, and the design of a run with a record on disk is not
    checked again (:func:`npmdm_cli.study.experiment.build_runs`). With ``jobs > 1`` each
    experiment is reported in a child process while the next one runs
    (:class:`npmdm_cli.report.background.BackgroundReports`), so both stages share the
    cores; every report is done when this returns. ``after_runs`` is called once the last
    experiment's runs are done, while its report may still be drawn in the child (the
    claims, which read only ``runs.csv`` and traces).
    """
    import contextlib

    from npmdm_cli.study.experiment import build_runs, git_provenance, run_experiment

    if jobs > 1:
        from npmdm_cli.report.background import BackgroundReports
        from npmdm_cli.report.stamp import STAMP

        # an experiment never reported: figures will be drawn, so the child imports
        # matplotlib at once, beside the parent's first runs
        warm = any(not (results_root / _folder(p, loaded) / STAMP).is_file() for p in paths)
        # forked before the first run: the child inherits no kernel or executor threads
        reports = BackgroundReports(jobs, warm=warm)
        report = reports.submit
    else:
        from npmdm_cli.report.pages import report_experiment

        reports = contextlib.nullcontext()

        def report(results_dir: Path) -> None:
            report_experiment(results_dir, jobs=jobs)

    names, failed = [], 0
    with reports:
        git = git_provenance()
        for path in paths:
            records = results_root / _folder(path, loaded) / "runs"
            parsed = (loaded or {}).pop(path, None)
            raw, base, runs, name = build_runs(path, None, loaded=parsed, records_dir=records)
            ctx = progress(name, len(runs)) if progress else contextlib.nullcontext()
            with ctx as advance:
                _, manifest = run_experiment(
                    path,
                    runs,
                    raw,
                    base,
                    name,
                    results_root / name,
                    jobs=jobs,
                    on_done=advance,
                    frame=False,
                    git=git,
                )
            report(results_root / name)
            failed += manifest["n_failed"]
            names.append(name)
            echo(
                f"{name}: {len(runs)} run{'s' if len(runs) != 1 else ''} "
                f"({manifest['n_computed']} computed, {manifest['n_reused']} reused, "
                f"{manifest['n_failed']} failed) in {manifest['wall_s']:.1f} s"
            )
        if after_runs is not None:
            after_runs()
    return names, failed


def _echo_lines(reproduced: pd.DataFrame, claims: pd.DataFrame) -> dict[str, list[str]]:
    """What is printed: the published-vs-simulated rows (``"rows"``) or the per-table
    summary (``"summary"``), each followed by the claims."""
    head = ["published vs simulated (ratio = simulated / published):"]
    tail = ["claims:", *claim_rows(claims)]
    return {
        "rows": [*head, *comparison_rows(reproduced), *tail],
        "summary": [*head, *summary_rows(reproduced), *tail],
    }


STAMP = ".reproduce-stamp.json"
"""The stamp of ``reproduction.csv`` and the printed lines in the results folder."""


def _reproduction(
    results_root: Path, names: list[str], claims_path: Path, need_frame: bool
) -> tuple[pd.DataFrame | None, dict[str, list[str]]]:
    """Write ``reproduction.csv``; return the reproduction (None if not needed) and the
    lines to print (:func:`_echo_lines`).

    Both follow from the experiments' ``comparison.csv``, ``claims.csv`` and this code:
    while the stamp (:data:`STAMP`) matches them and ``reproduction.csv`` is unchanged,
    nothing is read or written (and pandas is not imported) unless ``need_frame``.
    """
    from npmdm_cli.report import stamp

    parts = {
        "names": names,
        "comparisons": [stamp.file_sha(results_root / n / "comparison.csv") for n in names],
        "claims": stamp.file_sha(claims_path),
        "code": stamp.code_digest("thesis/reproduce.py", "thesis/claims.py"),
    }
    digest = stamp.digest_of(parts)
    out = results_root / "reproduction.csv"
    lines = stamp.load(results_root / STAMP, digest)
    if lines is not None and not need_frame:
        return None, lines
    import pandas as pd

    reproduced = gather(results_root, names)
    reproduced.to_csv(out, index=False, float_format="%.6g")
    lines = _echo_lines(reproduced, pd.read_csv(claims_path))
    stamp.save(results_root / STAMP, digest, [out], lines)
    return reproduced, lines


def _write_expected(
    expected_dir: Path, reproduced: pd.DataFrame, claims: pd.DataFrame, echo: Callable
) -> None:
    """``--update-expected``: the reproduction and the claims become the expectation."""
    expected_dir.mkdir(parents=True, exist_ok=True)
    reproduced.to_csv(expected_dir / "reproduction.csv", index=False, float_format="%.8g")
    claims.to_csv(expected_dir / "claims.csv", index=False)
    echo(f"expectation written to {expected_dir}")


def _check_expected(
    results_root: Path, expected_dir: Path, reproduced: pd.DataFrame, echo: Callable
) -> bool:
    """``--check``: print each regression; True if there is none."""
    problems = check(results_root, expected_dir, reproduced)
    for p in problems:
        echo(f"regression: {p}")
    if not problems:
        echo(f"check: no regression against {expected_dir} (rtol {CHECK_RTOL:.0%})")
    return not problems


def reproduce(
    configs_dir: Path | None,
    results_root: Path,
    *,
    only: list[int] | None = None,
    jobs: int = 1,
    do_check: bool = False,
    update_expected: bool = False,
    expected_dir: Path | None = None,
    echo: Callable[[str], None] = print,
    progress: Callable | None = None,
    show_rows: bool | None = None,
    model: str | None = None,
) -> int:
    """Run, report and (optionally) check the catalogue; returns the exit code.

    Parameters
    ----------
    configs_dir : pathlib.Path or None
        Catalogue folder; None: the one shipped with the package (:func:`catalogue_dir`).
    results_root : pathlib.Path
        Folder of the catalogue's results and report (only catalogue experiments).
    progress : callable, optional
        ``progress(label, total)`` -> context manager yielding a per-run callback.
    show_rows : bool, optional
        Print every published-vs-simulated row (default: with ``only``).
    model : str, optional
        Also run the catalogue on that calibrated overlay (``machine/NAME.yaml`` in the
        configs folder given, default ./configs, or a path), beside the nominal
        (:mod:`npmdm_cli.calibration.models`).

    Raises
    ------
    CatalogueError
        See :func:`select`.
    """
    from npmdm_cli.report.pages import report_catalogue
    from npmdm_cli.thesis.claims import write_claims

    # overlays (--model) live in the configs folder given, else in ./configs
    overlay_root = Path("configs") if configs_dir is None else Path(configs_dir)
    configs_dir = catalogue_dir() if configs_dir is None else Path(configs_dir)
    if model is not None:
        from npmdm_cli.calibration.output import resolve_overlay

        resolve_overlay(model, overlay_root)  # an unknown model fails before any run
    expected_dir = expected_dir or configs_dir / "expected"
    loaded: dict[Path, tuple[dict, dict]] = {}
    paths = select(configs_dir, only, loaded)
    results_root.mkdir(parents=True, exist_ok=True)
    # the claims need only runs.csv and traces: evaluated while the last reports are drawn
    claims: list[Path] = []
    names, failed = _run_catalogue(
        paths,
        results_root,
        jobs,
        echo,
        progress,
        loaded,
        after_runs=lambda: claims.append(write_claims(results_root)),
    )
    claims_path = claims[0]
    reproduced, lines = _reproduction(results_root, names, claims_path, do_check or update_expected)
    html = report_catalogue(results_root, names)
    for line in lines["rows" if (bool(only) if show_rows is None else show_rows) else "summary"]:
        echo(line)
    echo(f"-> {results_root / 'reproduction.csv'}, {results_root / 'claims.csv'}")
    echo(f"report: {html}")
    if model is not None:
        from npmdm_cli.calibration.models import reproduce_model

        stem = resolve_overlay(model, overlay_root).stem
        failed += reproduce_model(model, paths, overlay_root, results_root, jobs=jobs, echo=echo)
        html = report_catalogue(results_root, names, model=stem)
        echo(f"report (nominal and {stem} side by side): {html}")
    if update_expected:
        import pandas as pd

        _write_expected(expected_dir, reproduced, pd.read_csv(claims_path), echo)
    if do_check and not _check_expected(results_root, expected_dir, reproduced, echo):
        return 1
    return 1 if failed else 0
