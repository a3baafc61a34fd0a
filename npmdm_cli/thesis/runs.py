"""The catalogue of published experiments, and running it (``npmdm reproduce``).

:data:`CATALOGUE` lists the configs shipped in ``npmdm_cli/thesis/catalogue`` (linked as
``configs/``), in the thesis's order; :func:`select` picks those reproducing some tables and
:func:`run_catalogue` runs (or reuses) and reports each into ``<results>/<experiment>/``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.compare import parse_tables
from npmdm_cli.report.background import BackgroundReports
from npmdm_cli.report.pages import report_experiment
from npmdm_cli.report.stamp import STAMP
from npmdm_cli.study.experiment import build_runs, git_provenance, run_experiment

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


def _folder(path: Path, loaded: dict[Path, tuple[dict, dict]] | None) -> str:
    """The experiment folder of a catalogue config, as load_config names it: "name", else
    the file's stem."""
    parsed = (loaded or {}).get(path)
    named = parsed[0].get("name") if parsed is not None and isinstance(parsed[0], dict) else None
    return named if isinstance(named, str) else path.stem


def run_catalogue(
    paths: list[Path],
    results_root: Path,
    jobs: int,
    echo: Callable[[str], None],
    progress: Callable | None,
    loaded: dict[Path, tuple[dict, dict]] | None = None,
    after_runs: Callable[[], Any] | None = None,
    tuned: dict[Path, str] | None = None,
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
    if jobs > 1:
        # an experiment never reported: figures will be drawn, so the child imports
        # matplotlib at once, beside the parent's first runs
        warm = any(not (results_root / _folder(p, loaded) / STAMP).is_file() for p in paths)
        if warm:
            # imported once, before the fork, for both: the child's reports need it, and so
            # do the runs.csv of the runs computed here
            import pandas  # noqa: F401
        # forked before the first run: the child inherits no kernel or executor threads
        reports = BackgroundReports(jobs, warm=warm)
        report = reports.submit
    else:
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
                    controller_overlay=(tuned or {}).get(path),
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
