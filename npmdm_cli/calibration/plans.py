"""The experiments of a calibration prepared for repeated evaluation, and its coordinates.

A :class:`Plan` is one experiment config loaded once, restricted to the controllers the
published cells need, with its noise seeds pinned (common random numbers) and each cell
located in its run matrix (:func:`locate`, :func:`plan`); :func:`runs_for` sets a
parameter vector on it. :func:`to_values` and :func:`to_unit` map the optimiser's unit
cube to parameter values (log or linear in the bounds). Used by
:class:`npmdm_cli.calibration.objective.Evaluator`.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.calibration.config import CalibrationConfig
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import set_path
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.compare import compare
from npmdm_cli.study.matrix import Run, expand

CATALOGUE_DIR = Path(__file__).resolve().parents[1] / "thesis" / "catalogue"


def resolve_config(name: str, base_dir: Path) -> Path:
    """An experiment config: a path (relative to ``base_dir`` or the cwd) or a catalogue stem."""
    for cand in (Path(name), base_dir / name, CATALOGUE_DIR / f"{name}.yaml"):
        if cand.is_file():
            return cand
    stems = sorted(p.stem for p in CATALOGUE_DIR.glob("*.yaml"))
    raise ConfigError([f"{name}: no such experiment config (catalogue: {', '.join(stems)})"])


@dataclass
class Plan:
    """One experiment prepared for repeated evaluation.

    ``cell_run[i]`` is the position, in the experiment's run matrix, of the run that
    produces ``cells.iloc[i]``; the matrix order does not depend on the parameter values.
    """

    name: str
    path: Path
    raw: dict
    lines: dict
    cells: pd.DataFrame  # selected published cells, with ``weight`` and ``split``
    seeds: list[int]
    cell_run: list[int]
    label: str = ""  # the calibration's ``config`` entry (for ``only``)


def _restrict_controllers(raw: dict, presets: set[str]) -> None:
    ctrls = raw.get("controllers") or []
    keep = [c for c in ctrls if (c if isinstance(c, str) else (c or {}).get("preset")) in presets]
    raw["controllers"] = keep


def _key(c: pd.Series) -> tuple:
    table = c["table"] if c["table"] == "fig60" else int(c["table"])
    return (table, str(c["row_label"]), c["controller"], c["metric"])


def locate(runs: list[Run], tables: list) -> dict[tuple, int]:
    """Which run produces each published cell of ``tables``: ``{cell key: run position}``.

    :func:`npmdm_cli.published.compare.compare` does the matching (controller preset, and the
    row's swept key and value), on a frame of the runs whose metric columns hold each run's
    position, so the "simulated" value it returns is the run's position. Figure 60's cells
    match the ``dfmrac`` runs by their swept ``dob.kind``.
    """
    frame = pd.DataFrame(
        [
            {"run_key": r.key, "preset": r.ctrl.preset, "status": "ok", **r.swept,
             "max_error_nm": float(i), "rmse_nm": float(i)}
            for i, r in enumerate(runs)
        ]
    )  # fmt: skip
    sweep_keys = list(runs[0].swept) if runs else []
    out: dict[tuple, int] = {}
    ints = sorted(t for t in tables if t != "fig60")
    if ints and len(frame):
        for _, r in compare(frame, ints, sweep_keys).iterrows():
            if not np.isfinite(r["simulated"]):
                continue  # a column whose controller this experiment does not run
            key = (int(r["table"]), str(r["row"]), r["controller"], r["metric"])
            if key in out:
                raise ConfigError([f"{key}: meets more than one run of the experiment"])
            out[key] = int(r["simulated"])
    if "fig60" in tables and "dob.kind" in frame:
        for i, r in enumerate(runs):
            if r.ctrl.preset == "dfmrac":
                for m in ("max_error_nm", "rmse_nm"):
                    out[("fig60", str(r.swept["dob.kind"]), "dfmrac", m)] = i
    return out


def plan(path: Path, cells: pd.DataFrame, free: list[str], strict: bool = True) -> Plan:
    """Load ``path``, keep the controllers the cells need, pin the noise seeds.

    ``strict``: every cell must be one the experiment produces (else a ConfigError);
    otherwise the cells it does not produce are dropped (hold-out experiments that share
    a table, e.g. Table 16's double steps and its multi-step row).
    """
    raw, lines = load_yaml(path)
    have = {
        c if isinstance(c, str) else (c or {}).get("preset") for c in raw.get("controllers") or []
    }
    absent = sorted(set(cells["controller"]) - have)
    if strict and absent:
        raise ConfigError(
            [f"{path}: runs no {absent} controller (it runs {sorted(map(str, have))})"]
        )
    cells = cells[cells["controller"].isin(have)]
    if cells.empty:
        raise ConfigError([f"{path}: produces none of the cells asked for"])
    _restrict_controllers(raw, set(cells["controller"]))
    name = raw.get("name") if isinstance(raw.get("name"), str) else path.stem
    runs = expand(raw, str(path), lines, experiment=name)
    sweep = raw.get("sweep") or {}
    swept = {**(sweep.get("product") or {}), **(sweep.get("zip") or {})}
    for key in free:
        clash = [s for s in swept if s == key or s.startswith(key + ".") or key.startswith(s + ".")]
        if clash:
            raise ConfigError(
                [f"parameters.{key}: {path} sweeps {clash[0]!r}; it cannot be a free parameter"]
            )
    where = locate(runs, sorted(set(cells["table"]), key=str))
    keys = [_key(c) for _, c in cells.iterrows()]
    missing = [k for k in keys if k not in where]
    if strict and missing:
        t, row, c, m = missing[0]
        raise ConfigError(
            [f"{path}: no run produces table {t} row {row!r} {c} {m} (not a cell of it)"]
        )
    keep = [k in where for k in keys]
    return Plan(
        name, path, raw, lines, cells[keep].reset_index(drop=True),
        [r.noise_seed for r in runs], [where[k] for k in keys if k in where],
    )  # fmt: skip


def runs_for(p: Plan, values: dict[str, float]) -> list[Run]:
    """The experiment's runs with ``values`` set at their dotted paths (seeds pinned)."""
    raw = copy.deepcopy(p.raw)
    for key, value in values.items():
        set_path(raw, key, value)
    runs = expand(raw, str(p.path), p.lines, experiment=p.name)
    return [dataclasses.replace(r, noise_seed=s) for r, s in zip(runs, p.seeds, strict=True)]


def to_values(cfg: CalibrationConfig, z: np.ndarray) -> dict[str, float]:
    """Unit coordinates ``z`` in [0, 1]^n -> parameter values (log or linear in the bounds)."""
    out = {}
    for zi, (key, spec) in zip(np.clip(z, 0.0, 1.0), cfg.parameters.items(), strict=True):
        lo, hi = spec.bounds
        if spec.scale == "log":
            v = 10.0 ** (math.log10(lo) + float(zi) * (math.log10(hi) - math.log10(lo)))
        else:
            v = lo + float(zi) * (hi - lo)
        out[key] = int(round(v)) if spec.integer else min(max(v, lo), hi)
    return out


def to_unit(cfg: CalibrationConfig, values: dict[str, float]) -> np.ndarray:
    """Inverse of :func:`to_values`."""
    z = []
    for key, spec in cfg.parameters.items():
        lo, hi, v = *spec.bounds, float(values[key])
        if spec.scale == "log":
            z.append((math.log10(v) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)))
        else:
            z.append((v - lo) / (hi - lo))
    return np.clip(np.array(z, dtype=float), 0.0, 1.0)


def initial_values(cfg: CalibrationConfig) -> dict[str, float]:
    """Each parameter's ``initial`` or, without one, its bounds' centre (in its scale)."""
    centre = to_values(cfg, np.full(len(cfg.parameters), 0.5))
    return {
        k: (p.initial if p.initial is not None else centre[k]) for k, p in cfg.parameters.items()
    }
