"""The Python API: what the ``npmdm`` command does, for notebooks and scripts.

::

    import npmdm_cli as npmdm

    runs = npmdm.run("configs/sine_sweep.yaml", overrides={"duration_s": 2})
    runs = npmdm.run({"duration_s": 2, "controllers": ["dfmrac"], "reference": {...}})
    again = npmdm.load("results/sine_sweep")
    table = npmdm.presets()
    rows = npmdm.reproduce(tables=[2])
    tuned = npmdm.tune("configs/tune/dfmrac_machine.yaml", jobs=2)

Each function validates its input as the command line does and raises one exception type,
:class:`NpmdmError`, whose message is the line(s) the command would print before exiting
with code 2. Apart from the configuration's error type (standard library only), every import
happens inside the functions, so ``import npmdm_cli`` stays cheap.
"""

from __future__ import annotations

import contextlib
import copy
import json
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from npmdm_cli.config.errors import ConfigError

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["NpmdmError", "load", "presets", "reproduce", "run", "tune"]


class NpmdmError(Exception):
    """A usage or configuration problem: the CLI's exit-code-2 message.

    Attributes
    ----------
    problems : list of str
        One line per problem, as ``npmdm`` prints them; ``str(error)`` joins them.
    """

    def __init__(self, problems: Sequence[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def user_problems(exc: BaseException) -> list[str] | None:
    """The lines ``npmdm`` prints for ``exc`` before exiting with code 2, else None.

    The same mapping as :func:`npmdm_cli.cli.app.guarded`: a config error prints its
    problems, the other user errors one ``npmdm: ...`` line.
    """
    if isinstance(exc, NpmdmError):
        return exc.problems
    if isinstance(exc, ConfigError):
        return list(exc.problems)
    from npmdm_cli.cli.app import UsageError
    from npmdm_cli.study.executors.base import SchedulerError
    from npmdm_cli.study.records import OutputDirError
    from npmdm_cli.thesis.runs import CatalogueError

    if isinstance(exc, (UsageError, OutputDirError, SchedulerError, CatalogueError)):
        return [f"npmdm: {exc}"]
    return None


def _checked_jobs(jobs: object) -> int:
    """``jobs`` if the CLI's ``--jobs`` would take it, else an :class:`NpmdmError`."""
    from npmdm_cli.cli.api_terms import jobs_problem

    problem = jobs_problem(jobs)
    if problem is not None:
        raise NpmdmError([problem])
    return jobs  # type: ignore[return-value]


@contextlib.contextmanager
def _as_npmdm_errors(function: str | None = None) -> Iterator[None]:
    """Raise the user errors inside as :class:`NpmdmError`, in the API's words (those of
    ``function``'s arguments: :func:`npmdm_cli.cli.api_terms.api_wording`)."""
    from npmdm_cli.cli.api_terms import api_wording

    try:
        yield
    except NpmdmError as exc:
        raise NpmdmError([api_wording(line, function) for line in exc.problems]) from None
    except Exception as exc:
        problems = user_problems(exc)
        if problems is None:
            raise
        raise NpmdmError([api_wording(line, function) for line in problems]) from None


def _set_options(overrides: Mapping[str, Any] | Sequence[str] | None) -> list[str]:
    """``{"a.b": 1}`` or ``["a.b=1"]`` as ``--set`` arguments.

    A mapping's values are Python values, written as JSON, which the CLI's parser
    (:func:`npmdm_cli.config.overrides.parse_scalar`) reads back unchanged: a string stays
    a string (``{"metrics.position": "true"}``), a list is a list
    (``{"controllers.1.gains": [1, 2]}``). The list form is the CLI's text
    (``["controllers.1.gains=[1, 2]"]``), parsed as ``--set`` parses it.
    """
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        return [f"{key}={json.dumps(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return [str(item) for item in overrides]


def run(
    config: str | Path | Mapping[str, Any],
    overrides: Mapping[str, Any] | Sequence[str] | None = None,
    *,
    model: str | None = None,
    controller_overlay: str | Path | None = None,
    out: str | Path | None = None,
    jobs: int = 1,
    force: bool = False,
    save_traces: bool = False,
) -> pd.DataFrame:
    """Run a config's whole run matrix, as ``npmdm run``; return its ``runs.csv`` frame.

    Parameters
    ----------
    config : str, pathlib.Path or mapping
        A YAML config file, or the config itself as a dict (problems then name ``<dict>``).
    overrides : mapping or sequence of str, optional
        ``{"reference.frequency_hz": 5}`` or ``["reference.frequency_hz=5"]``, as ``--set``.
    model : str, optional
        A calibrated overlay (``configs/machine/NAME.yaml`` or a path), as ``--model``;
        explicit ``overrides`` win over it. An ensemble is refused (run its members).
    controller_overlay : str or pathlib.Path, optional
        A tuned controller written by :func:`tune` (``npmdm tune``), as
        ``--controller-overlay``: its preset's entries take the tuned values.
    out : str or pathlib.Path, optional
        Results folder (default ``results/<name>``, ``@model`` and ``+tuned`` appended as
        the CLI does), as ``--out``.
    jobs, force, save_traces
        As ``--jobs``, ``--force`` and ``--save-traces``.

    Returns
    -------
    pandas.DataFrame
        One row per run (``run_key, controller, status``, swept keys, metrics);
        ``frame.attrs["manifest"]`` holds ``manifest.json`` and ``frame.attrs["out"]`` the
        results folder. Failed runs are rows with ``status`` other than ``"ok"``.

    Raises
    ------
    NpmdmError
        On an invalid config, override, overlay or results folder.
    """
    jobs = _checked_jobs(jobs)
    with _as_npmdm_errors("run"):
        from npmdm_cli.calibration.run_setup import prepare_run
        from npmdm_cli.cli.app import UsageError
        from npmdm_cli.study.experiment import run_experiment

        if isinstance(config, Mapping):
            raw_in = copy.deepcopy(dict(config))
            path = Path("<dict>")
            loaded: tuple[dict, dict] | None = (raw_in, {})
            stem = raw_in.get("name") if isinstance(raw_in.get("name"), str) else "experiment"
        else:
            path, loaded = Path(config), None
            stem = path.stem
        if model is not None:  # as `npmdm run --model`: an ensemble is its members' runs
            from npmdm_cli.calibration import registry

            where = registry.resolve(model)
            if registry.is_ensemble(where):
                members = ", ".join(map(str, registry.read_ensemble(where).members))
                raise UsageError(
                    f"--model {model}: an ensemble; run each member ({members}) with "
                    "model=MEMBER, or `npmdm run CONFIG --model` for the band"
                )
        setup = prepare_run(
            path, _set_options(overrides), stem=stem, model=model,
            controller_overlay=controller_overlay, loaded=loaded,
        )  # fmt: skip
        if isinstance(config, Mapping):
            setup.name = stem
        out_dir = setup.results_folder(out)
        frame, manifest = run_experiment(
            path, setup.runs, setup.raw, setup.base, setup.name, out_dir, jobs=jobs,
            force=force, save_traces=save_traces, sets=setup.sets, model=setup.record,
            controller_overlay=setup.tuned,
        )  # fmt: skip
    frame.attrs["manifest"] = manifest
    frame.attrs["out"] = str(out_dir)
    return frame


def _load_one(folder: Path) -> pd.DataFrame:
    import pandas as pd

    frame = pd.read_csv(folder / "runs.csv", dtype={"status": str, "reason": str})
    frame.attrs["manifest"] = json.loads((folder / "manifest.json").read_text())
    frame.attrs["out"] = str(folder)
    return frame


def load(results_dir: str | Path) -> pd.DataFrame:
    """Results written by ``npmdm run`` or ``npmdm reproduce``, as one frame.

    Parameters
    ----------
    results_dir : str or pathlib.Path
        An experiment's folder (``npmdm run --out``: ``runs.csv`` and ``manifest.json``),
        or a results root holding several (``results/``, ``results/reproduction``), as
        ``npmdm report`` takes them.

    Returns
    -------
    pandas.DataFrame
        An experiment's folder: its ``runs.csv``, with ``frame.attrs["manifest"]``
        (``manifest.json``: resolved config, metric window, provenance). A results root:
        every experiment's ``runs.csv`` concatenated, with a first column ``experiment``
        (the folder below the root, e.g. ``table02_sine_sim``); columns one experiment
        lacks are empty in its rows, and ``frame.attrs["manifests"]`` maps each
        experiment to its manifest. ``frame.attrs["out"]`` is the folder read.

    Raises
    ------
    NpmdmError
        If the folder holds neither an experiment nor, at any depth, experiments.
    """
    import pandas as pd

    from npmdm_cli.report.pages import experiment_dirs

    root = Path(results_dir)
    if (root / "runs.csv").is_file() and (root / "manifest.json").is_file():
        return _load_one(root)
    found = [d for d in experiment_dirs(root) if (d / "manifest.json").is_file()]
    if not found:
        raise NpmdmError(
            [
                f"npmdm: {root}: no runs.csv and manifest.json, here or below (the --out "
                "folder of npmdm run, or a results root such as results/reproduction)"
            ]
        )
    frames = {d.relative_to(root).as_posix(): _load_one(d) for d in found}
    frame = pd.concat([f.assign(experiment=name) for name, f in frames.items()], ignore_index=True)
    frame = frame[["experiment", *[c for c in frame.columns if c != "experiment"]]]
    frame.attrs = {
        "manifests": {name: f.attrs["manifest"] for name, f in frames.items()},
        "out": str(root),
    }
    return frame


def presets(name: str | None = None) -> pd.DataFrame | pd.Series:
    """The controller presets, as ``npmdm presets [NAME]``.

    Parameters
    ----------
    name : str, optional
        One preset (``"dfmrac"``); default all.

    Returns
    -------
    pandas.DataFrame or pandas.Series
        All presets: one row each, indexed by name, columns ``law, features, gains, omega,
        parameters, observer`` (gains of Table 12; ``parameters`` the law's own, with
        their defaults). With ``name``: that preset's row, a Series with those entries.

    Raises
    ------
    NpmdmError
        For an unknown ``name``, with the CLI's suggestion.
    """
    import pandas as pd

    from npmdm_cli.cli.presets import find_preset, preset_rows

    frame = pd.DataFrame(preset_rows()).set_index("preset")
    if name is None:
        return frame
    with _as_npmdm_errors():
        find_preset(name, preset_rows())
    return frame.loc[name]


def reproduce(
    tables: Sequence[int] | None = None,
    *,
    results: str | Path = "results/reproduction",
    jobs: int = 1,
    check: bool = False,
    model: str | None = None,
    configs: str | Path | None = None,
    controller_overlay: str | Path | None = None,
) -> pd.DataFrame:
    """Run the catalogue of published experiments, as ``npmdm reproduce``.

    Parameters
    ----------
    tables : sequence of int, optional
        Thesis tables to reproduce (``--only``); default all.
    results, jobs, model, configs, controller_overlay
        As ``--results``, ``--jobs``, ``--model``, ``--configs`` and
        ``--controller-overlay`` (a tuned controller from :func:`tune`).
    check : bool
        Compare against the committed expectation (``--check``).

    Returns
    -------
    pandas.DataFrame
        ``<results>/reproduction.csv``: published against simulated, one row per cell;
        ``frame.attrs["exit_code"]`` is the command's (1: a regression with ``check``).

    Raises
    ------
    NpmdmError
        On an unknown table or an unreadable catalogue.
    """
    import pandas as pd

    jobs = _checked_jobs(jobs)
    with _as_npmdm_errors("reproduce"):
        from npmdm_cli.thesis.reproduce import reproduce as _reproduce

        root = Path(results)
        only = [int(t) for t in tables] if tables is not None else None
        code = _reproduce(
            Path(configs) if configs is not None else None, root, only=only, jobs=jobs,
            do_check=check, echo=lambda _line: None, show_rows=False, model=model,
            controller_overlay=Path(controller_overlay) if controller_overlay is not None else None,
        )  # fmt: skip
    path = root / "reproduction.csv"
    frame = pd.read_csv(path) if path.is_file() else pd.DataFrame()
    frame.attrs["exit_code"] = code
    frame.attrs["out"] = str(root)
    return frame


def tune(
    config: str | Path,
    *,
    results: str | Path = "results",
    jobs: int = 1,
    budget: int | None = None,
    scheduler: str | None = None,
    configs: str | Path = "configs",
) -> pd.DataFrame:
    """Tune a controller on machine models, judged on held-out scenarios, as ``npmdm tune``.

    Parameters
    ----------
    config : str or pathlib.Path
        A tuning config (``configs/tune/``; :mod:`npmdm_cli.tuning.config`).
    results, jobs, budget, scheduler
        As ``--results``, ``--jobs``, ``--budget`` and ``--scheduler``.
    configs : str or pathlib.Path
        Folder whose ``machine/`` holds the models named by the config (beside the
        shipped ones), as the command's working folder ``configs``.

    Returns
    -------
    pandas.DataFrame
        ``<results>/<name>/comparison.csv``: baseline (Table 12's controller as the config
        gives it) against tuned, one row per scenario set, scenario, model and metric;
        ``frame.attrs["tune"]`` holds ``tune.json`` (tuned parameters, objective per
        model, scores), ``frame.attrs["overlay"]`` the controller overlay written (what
        ``run`` and ``reproduce`` accept as ``--controller-overlay``) and
        ``frame.attrs["out"]`` the results folder.

    Raises
    ------
    NpmdmError
        On an invalid tuning config (unknown path, empty bounds, unknown model, ...), with
        the lines ``npmdm tune`` prints before exiting with code 2.
    npmdm_cli.tuning.session.TuningFailed
        Every evaluated point failed in every training run (the command's exit 1).
    KeyboardInterrupt
        :class:`npmdm_cli.calibration.session.CalibrationInterrupted` on Ctrl-C or SIGTERM,
        after ``tune.json`` and the overlay hold the best point so far.
    """
    import pandas as pd

    jobs = _checked_jobs(jobs)
    with _as_npmdm_errors("tune"):
        from npmdm_cli.tuning.config import overlay_path
        from npmdm_cli.tuning.paths import load_tuning
        from npmdm_cli.tuning.session import tune as _tune

        source = Path(config)
        cfg, _ = load_tuning(source)
        doc = _tune(
            source, results_root=Path(results), jobs=jobs, scheduler=scheduler,
            max_evaluations=budget, configs_dir=Path(configs), echo=lambda _line: None,
        )  # fmt: skip
    out = Path(results) / cfg.name
    frame = pd.read_csv(out / "comparison.csv")
    frame.attrs["tune"] = doc
    frame.attrs["overlay"] = str(overlay_path(cfg, source, Path(results)))
    frame.attrs["out"] = str(out)
    return frame
