"""One experiment end to end: config file -> run matrix -> runs -> runs.csv + manifest.json.

Shared by ``npmdm run`` and ``npmdm reproduce``.
"""

from __future__ import annotations

import functools
import json
import subprocess
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from npmdm_cli.config import limits
from npmdm_cli.config.errors import (
    ConfigError,
    clip,
    format_validation_error,
    valid_keys_from_model,
)
from npmdm_cli.config.overrides import apply_override, parse_set_option
from npmdm_cli.config.schema import ExperimentConfig, experiment_name
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.control.design import DesignError
from npmdm_cli.fingerprint import PACKAGE_ROOT, __version__, library_version
from npmdm_cli.study import design_check, designs  # by module: tests patch them
from npmdm_cli.study.matrix import Run, content_hash, expand
from npmdm_cli.util import run_size

if TYPE_CHECKING:
    import pandas as pd


def load_config(
    path: Path, sets: list[str] | None, loaded: tuple[dict, dict] | None = None
) -> tuple[dict, dict, str]:
    """Read a YAML config and apply ``--set`` overrides; returns ``(raw, lines, name)``.

    ``loaded`` is ``load_yaml(path)`` when the caller has read the file already (the
    overrides are applied to it in place).
    """
    raw, lines = load_yaml(path) if loaded is None else loaded
    for item in sets or []:
        key, value = parse_set_option(item)
        apply_override(raw, key, value, lines)  # a problem there names the --set argument
    name = experiment_name(raw, path)
    return raw, lines, name


def _not_swept(raw: dict, key: str, path: Path) -> None:
    """Refuse a ``--set`` of a key the sweep sets in every run (its value would never run)."""
    sweep = raw.get("sweep")
    if not isinstance(sweep, dict):
        return
    for part in ("product", "zip"):
        swept = sweep.get(part)
        for k in swept if isinstance(swept, dict) else ():
            if key == k or key.startswith(f"{k}."):
                raise ConfigError(
                    f"{path}: --set {clip(key)}: {k} is swept (sweep.{part}), so every run "
                    f"takes the sweep's value; change sweep.{part}.{k} instead"
                )


def _valid_keys() -> dict:
    try:
        return valid_keys_from_model(ExperimentConfig)
    except Exception:  # noqa: BLE001 - suggestions are a nicety
        return {}


def build_runs(
    path: Path,
    sets: list[str] | None,
    *,
    loaded: tuple[dict, dict] | None = None,
    records_dir: Path | None = None,
) -> tuple[dict, ExperimentConfig, list[Run], str]:
    """Load, validate and expand a config; check every distinct design is possible.

    Parameters
    ----------
    path : pathlib.Path
        The config file.
    sets : list of str or None
        ``--set KEY=VALUE`` overrides.
    loaded : tuple, optional
        ``load_yaml(path)`` if the caller has read the file already.
    records_dir : pathlib.Path, optional
        The ``runs/`` folder the runs will be recorded in. A run whose record file is
        there has its design checked no more: its key hashes the code and the scenario,
        so that very design was computed when the record was made (the design is
        deterministic). A record that then fails verification is recomputed with the
        same design.

    Raises
    ------
    ConfigError
        On an invalid config or a design that cannot be computed.
    """
    raw, lines, name = load_config(path, sets, loaded)
    try:
        base = ExperimentConfig.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(
            format_validation_error(exc, str(path), lines, _valid_keys(), data=raw)
        ) from None
    keys = [parse_set_option(item)[0] for item in sets or []]
    if not any(k == "sweep" or k.startswith("sweep.") for k in keys):  # else: both were set
        for key in keys:  # after validation: a bad value is named first
            _not_swept(raw, key, path)
    runs = expand(raw, str(path), lines, experiment=name)
    seen: set[str] = set()
    for r in runs:
        if records_dir is not None and (records_dir / f"{r.key}.json").is_file():
            continue
        h = content_hash(r.scenario.design.model_dump(mode="json"))
        obs = r.ctrl.observer_settings()  # the observer's Riccati design is checked, too
        ho = content_hash([h, r.scenario.sample_time_s, r.scenario.feedforward, r.ctrl.label])
        if h in seen and (obs is None or ho in seen):
            continue
        seen.update((h, ho))
        try:
            if obs is None:  # no solve (nor scipy) where numpy makes the verdict certain
                design_check.check_design(r.scenario)
            else:
                designs.observer_design(r.scenario, r.ctrl, designs.make_design(r.scenario))
        except DesignError as exc:
            raise ConfigError([f"{path}: design: {exc}"]) from None
    return raw, base, runs, name


def resolved_config(cfg) -> dict:
    """``cfg`` (an :class:`~npmdm_cli.config.schema.ExperimentConfig`) as a plain dict.

    Every default is filled in; a controller's ``features``, ``gains`` and (for the
    derivative-free law, Eq. 103) ``omega`` are its preset's when the config gives none.
    """
    data = cfg.model_dump(mode="json")
    for entry, ctrl in zip(data["controllers"], cfg.controllers, strict=True):
        _, features, gains, omega = ctrl.law_features_gains()
        entry["features"] = list(features)
        entry["gains"] = list(gains)
        if "omega" in entry:
            entry["omega"] = list(omega)
    return data


#: ``code_source`` of a manifest when the package is not a git checkout's (pip-installed).
INSTALLED = "installed package, no git"


def git_provenance(directory: Path | None = None) -> dict[str, Any]:
    """Where the running code comes from: the git revision and dirty flag of its checkout.

    The code is the package's own: its revision is that of the checkout whose top level
    holds ``npmdm_cli/`` (default), whatever the working directory. An installed package
    (site-packages, even inside another repository) has none: ``git_revision`` and
    ``git_dirty`` are None and ``code_source`` says :data:`INSTALLED`.

    Parameters
    ----------
    directory : pathlib.Path, optional
        The checkout to ask instead of the package's (tests).

    Returns
    -------
    dict
        ``git_revision``, ``git_dirty`` and ``code_source`` (the checkout's folder, or
        :data:`INSTALLED`).
    """
    root = PACKAGE_ROOT.parent if directory is None else Path(directory).resolve()
    none = {"git_revision": None, "git_dirty": None, "code_source": INSTALLED}
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--show-toplevel", "HEAD"],
            capture_output=True, text=True, timeout=5,
        )  # fmt: skip
        lines = rev.stdout.split()
        if rev.returncode != 0 or len(lines) != 2 or Path(lines[0]).resolve() != root:
            return none
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
        )
        return {
            "git_revision": lines[1],
            "git_dirty": bool(dirty.stdout.strip()),
            "code_source": str(root),
        }
    except (OSError, subprocess.SubprocessError):
        return none


def versions() -> dict[str, str]:
    """Versions of npmdm, Python and the numerical libraries (from their metadata: a
    reused experiment imports neither numba nor scipy nor pandas for them)."""
    return dict(_versions())


@functools.cache
def _versions() -> tuple[tuple[str, str], ...]:
    """:func:`versions`, read once per process (reading the metadata is ~5 ms a package)."""
    out = [("npmdm", __version__), ("python", sys.version.split()[0])]
    out += [
        (lib, library_version(lib)) for lib in ("numpy", "scipy", "numba", "pandas", "pydantic")
    ]
    return tuple(out)


def default_out_dir(name: str, model: dict | None, tuned: str | None) -> Path:
    """``results/<name>``, with ``@<model>`` for a machine model's runs (their own folder)
    and ``+<overlay>`` for a tuned controller's, as ``run`` names them."""
    folder = name if model is None else f"{name}@{model['name']}"
    return Path("results") / (folder + (f"+{tuned}" if tuned else ""))


def check_model_folder(out_dir: Path, model: str) -> None:
    """Refuse a results folder whose manifest.json names another model than ``model``
    (``nominal`` without ``--model``): one model's runs never overwrite another's."""
    from npmdm_cli.study.records import read_bounded  # as run_experiment's

    try:  # a FIFO or a huge file in its place is never read
        data = read_bounded(Path(out_dir) / "manifest.json", 16 << 20)
        if data is None:
            return  # no manifest: nothing to overwrite
        recorded = json.loads(data).get("model")
    except (OSError, ValueError, AttributeError):
        return  # no readable manifest: nothing to overwrite
    name = recorded.get("name", "nominal") if isinstance(recorded, dict) else "nominal"
    if name != model:
        raise ConfigError(
            [f"npmdm: {out_dir}: holds the results of model {name!r}; runs with {model!r} "
             "would overwrite them (give another --out)"]
        )  # fmt: skip


def check_trace_budget(config: Path | str, runs: list[Run]) -> None:
    """Refuse, before any run, traces that would not fit the run budget (one line, exit 2).

    Validation cannot know whether traces are kept (``--save-traces``); a run that keeps
    them checks :func:`npmdm_cli.util.run_size.trace_memory_bytes` here, not in the kernel
    call, so that an over-budget trace is a usage error and never a ``failed`` record.
    """
    for r in runs:
        cfg = r.scenario
        n_features = len(r.ctrl.law_features_gains()[1])
        need = run_size.trace_memory_bytes(
            cfg.duration_s, cfg.sample_time_s, n_features, cfg.traces.every
        )
        if need > limits.RUN_MEMORY_BUDGET_BYTES:
            raise ConfigError(
                [
                    f"{config}: traces.every: traces of {cfg.duration_s:g} s every "
                    f"{cfg.traces.every} samples need {need / 2**30:.3g} GiB, over the "
                    f"{limits.RUN_MEMORY_BUDGET_BYTES / 2**30:g} GiB budget (raise traces.every)"
                ]
            )


def run_experiment(
    config: Path,
    runs: list[Run],
    raw: dict,
    base: ExperimentConfig,
    name: str,
    out_dir: Path,
    *,
    jobs: int = 1,
    force: bool = False,
    save_traces: bool = False,
    sets: list[str] | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    scheduler: str | None = None,
    frame: bool = True,
    git: dict[str, Any] | None = None,
    model: dict[str, Any] | None = None,
    controller_overlay: str | None = None,
) -> tuple[pd.DataFrame | None, dict[str, Any]]:
    """Run a matrix into ``out_dir``; write runs.csv and manifest.json; return both.

    ``frame`` False returns None instead of the runs.csv frame when runs.csv was already
    up to date (:func:`records.write_runs_csv`: pandas is then not needed). ``git`` is
    :func:`git_provenance` if the caller has it (one call for many experiments).
    ``model`` is the machine model's record (:func:`npmdm_cli.calibration.registry.model_record`;
    None: nominal), kept in manifest.json and named in runs.csv's ``model`` column.
    ``controller_overlay`` names the tuned controller applied (``--controller-overlay``),
    kept as the manifest's ``controller_overlay``: a verdict does not judge such runs.

    Raises
    ------
    records.OutputDirError
        If ``out_dir`` cannot be created or written (checked before any run).
    records.StorageError
        If a record, trace, runs.csv or manifest.json cannot be written: one line naming
        the path and the cause; exit code 1 when finished runs are kept.
    ConfigError
        If ``out_dir`` holds the results of another model (or of the nominal, for a model).
    """
    # not at the top: validate needs neither (~30 ms); by module: tests patch them
    from npmdm_cli.study import records, runner

    model_name = (model or {}).get("name", "nominal")
    check_model_folder(out_dir, model_name)
    records.check_out_dir(out_dir)
    save_traces = save_traces or base.traces.save
    if save_traces:
        check_trace_budget(config, runs)
    manifest: dict[str, Any] = {
        "experiment": name,
        "config_path": str(config),
        "config_hash": content_hash(raw),
        "overrides": list(sets or []),
        "resolved_config": resolved_config(base),
        "table": base.table,
        "sweep_keys": list(runs[0].swept) if runs else [],
        "controllers": [c.label for c in base.controllers],
        "n_runs": len(runs),
        "model": model or {"name": "nominal"},
        **({"controller_overlay": controller_overlay} if controller_overlay else {}),
        "started": datetime.now(UTC).isoformat(),
        **versions(),
        **(git_provenance() if git is None else git),
    }
    t0 = time.perf_counter()
    rows, computed = runner.run_records(
        runs,
        out_dir,
        jobs=jobs,
        force=force,
        save_traces=save_traces,
        on_done=on_done,
        scheduler=scheduler,
    )
    try:
        table = records.write_runs_csv(out_dir / "runs.csv", runs, rows, model_name)
        if table is None and frame:
            table = records.build_frame(runs, rows, model_name)
        manifest.update(
            finished=datetime.now(UTC).isoformat(),
            wall_s=round(time.perf_counter() - t0, 3),
            n_computed=computed,
            n_reused=len(runs) - computed,
            n_failed=sum(rows[k]["status"] != "ok" for k in records.frame_keys(runs, rows)),
            jobs=jobs,
            scheduler=scheduler,
        )
        records.atomic_write_text(
            out_dir / "manifest.json", json.dumps(manifest, indent=2, default=str)
        )
    except records.StorageError as exc:  # every run finished and is recorded: exit 1
        raise records.StorageError(
            f"{exc}; all {len(rows)} run(s) are kept under {out_dir / 'runs'} (rerun to "
            "rebuild the tables)",
            1,
        ) from None
    return table, manifest
