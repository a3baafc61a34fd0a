"""``npmdm reproduce``: run the catalogue of published experiments, report, check claims.

Runs every config of :data:`npmdm_cli.thesis.runs.CATALOGUE` (finished runs are reused
from their records) from the catalogue shipped with the package
(:func:`~npmdm_cli.thesis.runs.catalogue_dir`, so it works from any
directory), each into ``<results>/<experiment>/`` with its tables and ``comparison.csv``;
gathers them in ``<results>/reproduction.csv``, evaluates the thesis's claims into
``<results>/claims.csv`` and writes the catalogue report ``<results>/report.md`` /
``report.html``: reproduction table and claims first, then one section per catalogue
experiment (never other experiments that happen to be under the same folder). The default
results folder is ``results/reproduction`` (:data:`DEFAULT_RESULTS`), apart from the
scratch experiments of ``npmdm run``. With ``check`` it compares against the committed
expectation (:mod:`npmdm_cli.thesis.check`); any difference is a regression (exit code 1).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from npmdm_cli.config.controller_overlay import (
    apply_controller_overlay,
    read_controller_overlay,
    runs_preset,
)
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.report.claims import write_claims
from npmdm_cli.report.pages import report_catalogue
from npmdm_cli.thesis.reproduction import write_reproduction
from npmdm_cli.thesis.runs import catalogue_dir, run_catalogue, select

DEFAULT_RESULTS = Path("results") / "reproduction"
"""Where ``npmdm reproduce`` writes unless given ``--results``."""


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
    controller_overlay: Path | None = None,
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
        (:mod:`npmdm_cli.thesis.calibrated`); an ensemble runs it on each member and adds
        the prediction band of every published cell (:mod:`npmdm_cli.thesis.bands`).
    controller_overlay : pathlib.Path, optional
        A tuned controller (:mod:`npmdm_cli.config.controller_overlay`) applied to every
        experiment that runs its preset; the others run as the catalogue gives them. With
        ``model`` the model's runs get it too (``<results>/models/<model>/``).

    Raises
    ------
    npmdm_cli.thesis.runs.CatalogueError
        See :func:`~npmdm_cli.thesis.runs.select`.
    """
    if controller_overlay is not None and (do_check or update_expected):
        what = "checked against" if do_check else "written into"
        raise ConfigError(
            [f"--controller-overlay {controller_overlay}: a tuned run cannot be {what} the "
             "catalogue's expectation (its experiments are not judged)"]
        )  # fmt: skip
    # overlays (--model) live in the configs folder given, else in ./configs
    overlay_root = Path("configs") if configs_dir is None else Path(configs_dir)
    configs_dir = catalogue_dir() if configs_dir is None else Path(configs_dir)
    if model is not None:
        from npmdm_cli.calibration.registry import resolve  # late: pandas, --model only

        resolve(model, overlay_root)  # an unknown model fails before any run
    expected_dir = expected_dir or configs_dir / "expected"
    loaded: dict[Path, tuple[dict, dict]] = {}
    paths = select(configs_dir, only, loaded)
    tuned: dict[Path, str] = {}
    if controller_overlay is not None:
        tuned = _apply_controller_overlay(controller_overlay, paths, loaded, echo)
    results_root.mkdir(parents=True, exist_ok=True)
    # the claims need only runs.csv and traces: evaluated while the last reports are drawn
    claims: list[Path] = []
    names, failed = run_catalogue(
        paths,
        results_root,
        jobs,
        echo,
        progress,
        loaded,
        after_runs=lambda: claims.append(write_claims(results_root)),
        tuned=tuned,
    )
    claims_path = claims[0]
    reproduced, lines = write_reproduction(
        results_root, names, claims_path, do_check or update_expected
    )
    html = report_catalogue(results_root, names)
    for line in lines["rows" if (bool(only) if show_rows is None else show_rows) else "summary"]:
        echo(line)
    echo(f"-> {results_root / 'reproduction.csv'}, {results_root / 'claims.csv'}")
    echo(f"report: {html}")
    if model is not None:
        from npmdm_cli.thesis.calibrated import reproduce_model  # late: pandas, --model only

        stem = resolve(model, overlay_root).stem
        failed += reproduce_model(
            model,
            paths,
            overlay_root,
            results_root,
            jobs=jobs,
            echo=echo,
            controller_overlay=controller_overlay,
        )
        html = report_catalogue(results_root, names, model=stem)
        echo(f"report (nominal and {stem} side by side): {html}")
    if update_expected or do_check:
        from npmdm_cli.thesis import check  # late: pandas, needed only to compare or write

        if update_expected:
            ran = set(names) if only else None  # a partial run keeps the others' rows
            check.write_expected(expected_dir, reproduced, claims_path, echo, ran)
        if do_check and not check.check_expected(results_root, expected_dir, reproduced, echo):
            return 1
    return 1 if failed else 0


def _apply_controller_overlay(
    source: Path, paths: list[Path], loaded: dict[Path, tuple[dict, dict]], echo
) -> dict[Path, str]:
    """Apply the tuned controller to the loaded experiments that run its preset; the
    overlay's name by each experiment it changed (their verdicts leave them out)."""
    ov = read_controller_overlay(source)
    hit = []
    for path in paths:
        raw = loaded.get(path, (None,))[0]
        if runs_preset(raw, ov.preset()):
            apply_controller_overlay(raw, ov, source)
            hit.append(path.stem)
    if not hit:
        raise ConfigError(
            [f"--controller-overlay {source}: no experiment selected runs {ov.preset()}"]
        )
    echo(f"controller overlay {ov.name} ({ov.status}): {ov.preset()} tuned in {len(hit)} of "
         f"{len(paths)} experiments (not judged against the thesis's tables)")  # fmt: skip
    return {path: ov.name for path in paths if path.stem in hit}
