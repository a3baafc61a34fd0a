"""One experiment end to end: config file -> run matrix -> runs -> runs.csv + manifest.json.

Shared by ``npmdm run`` and ``npmdm reproduce``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from npmdm_cli import __version__
from npmdm_cli.config.loader import (
    ConfigError,
    apply_override,
    format_validation_error,
    load_yaml,
    parse_set_option,
    valid_keys_from_model,
)
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study.matrix import Run, content_hash, expand

if TYPE_CHECKING:
    import pandas as pd


def load_config(path: Path, sets: list[str] | None) -> tuple[dict, dict, str]:
    """Read a YAML config and apply ``--set`` overrides; returns ``(raw, lines, name)``."""
    raw, lines = load_yaml(path)
    for item in sets or []:
        key, value = parse_set_option(item)
        apply_override(raw, key, value, lines)  # a problem there names the --set argument
    name = raw.get("name") if isinstance(raw.get("name"), str) else Path(path).stem
    return raw, lines, name


def _valid_keys() -> dict:
    try:
        return valid_keys_from_model(ExperimentConfig)
    except Exception:  # noqa: BLE001 - suggestions are a nicety
        return {}


def build_runs(path: Path, sets: list[str] | None) -> tuple[dict, ExperimentConfig, list[Run], str]:
    """Load, validate and expand a config; check every distinct design is possible."""
    from npmdm_cli.control.design import DesignError
    from npmdm_cli.study.design_check import check_design
    from npmdm_cli.study.designs import make_design, observer_design

    raw, lines, name = load_config(path, sets)
    try:
        base = ExperimentConfig.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(
            format_validation_error(exc, str(path), lines, _valid_keys(), data=raw)
        ) from None
    runs = expand(raw, str(path), lines, experiment=name)
    seen: set[str] = set()
    for r in runs:
        h = content_hash(r.scenario.design.model_dump(mode="json"))
        obs = r.ctrl.observer_settings()  # -- observer: its Riccati design is checked, too
        ho = content_hash([h, r.scenario.sample_time_s, r.scenario.feedforward, r.ctrl.label])
        if h in seen and (obs is None or ho in seen):
            continue
        seen.update((h, ho))
        try:
            if obs is None:  # skips the solve for a design known to succeed
                check_design(r.scenario)
            else:
                observer_design(r.scenario, r.ctrl, make_design(r.scenario))
        except DesignError as exc:
            raise ConfigError([f"{path}: design: {exc}"]) from None
    return raw, base, runs, name


def git_provenance(directory: Path | None = None) -> dict[str, Any]:
    """Git revision and dirty flag of the checkout holding ``directory`` (default: cwd).

    The working directory, not the installed package, is what a run is made from: the
    configs and the results live there (None outside a checkout, or without git).
    """
    root = Path.cwd() if directory is None else Path(directory)
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5
        )
        if rev.returncode != 0:
            return {"git_revision": None, "git_dirty": None}
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
        )
        return {"git_revision": rev.stdout.strip(), "git_dirty": bool(dirty.stdout.strip())}
    except (OSError, subprocess.SubprocessError):
        return {"git_revision": None, "git_dirty": None}


def versions() -> dict[str, str]:
    import numba
    import numpy
    import pandas
    import pydantic
    import scipy

    return {
        "npmdm": __version__,
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "pandas": pandas.__version__,
        "pydantic": pydantic.__version__,
    }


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
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Run a matrix into ``out_dir``; write runs.csv and manifest.json; return both.

    Raises
    ------
    records.OutputDirError
        If ``out_dir`` cannot be created or written (checked before any run).
    """
    from npmdm_cli.study.records import atomic_write_text, check_out_dir, write_frame
    from npmdm_cli.study.runner import run_matrix

    check_out_dir(out_dir)
    save_traces = save_traces or base.traces.save
    manifest: dict[str, Any] = {
        "experiment": name,
        "config_path": str(config),
        "config_hash": content_hash(raw),
        "overrides": list(sets or []),
        "resolved_config": base.model_dump(mode="json"),
        "table": base.table,
        "sweep_keys": list(runs[0].swept) if runs else [],
        "controllers": [c.label for c in base.controllers],
        "n_runs": len(runs),
        "started": datetime.now(UTC).isoformat(),
        **versions(),
        **git_provenance(),
    }
    t0 = time.perf_counter()
    frame, computed = run_matrix(
        runs,
        out_dir,
        jobs=jobs,
        force=force,
        save_traces=save_traces,
        on_done=on_done,
        scheduler=scheduler,
    )
    write_frame(frame, out_dir / "runs.csv")
    manifest.update(
        finished=datetime.now(UTC).isoformat(),
        wall_s=round(time.perf_counter() - t0, 3),
        n_computed=computed,
        n_reused=len(runs) - computed,
        n_failed=int((frame["status"] != "ok").sum()),
        jobs=jobs,
        scheduler=scheduler,
    )
    atomic_write_text(out_dir / "manifest.json", json.dumps(manifest, indent=2, default=str))
    return frame, manifest
