"""The scenarios of a tuning on their models, run in batches through the study executors.

A :class:`Case` is one scenario (an experiment config, its ``set`` and ``rows``) on one
model (``nominal``, a machine-model overlay, or each member of an ensemble): the experiment
loaded once with the model's keys applied and its noise seeds pinned to the baseline's. A
parameter vector sets the tuned controller (the experiment's only one) and the design and
DOB paths (:mod:`.paths`); every case's runs at every point of a batch go to
:func:`npmdm_cli.study.runner.run_matrix` together, as calibration's evaluator does.
:class:`TuneEvaluator` has the interface of
:class:`npmdm_cli.calibration.objective.Evaluator` that the optimisers of
:mod:`npmdm_cli.calibration.optimise` use (``cfg``, ``evaluate_many``, ``residuals``,
``objective``, ``budget``, ``best``, ``history``).
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration import registry
from npmdm_cli.calibration.objective import BestSoFar
from npmdm_cli.calibration.plans import CATALOGUE_DIR, resolve_config
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import PathError, scoped_values, set_path
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.study.designs import make_design
from npmdm_cli.study.matrix import Run, expand
from npmdm_cli.study.runner import run_matrix
from npmdm_cli.tuning import objective as O
from npmdm_cli.tuning.config import NOMINAL, Scenario, TuningConfig, WeightGrowth
from npmdm_cli.tuning.margins import constraint_margins, lyapunov_ok
from npmdm_cli.tuning.paths import (
    base_controller,
    is_experiment_key,
    split_values,
    tuned_controller,
)

#: The runs.csv columns the constraints read (written by the anti-windup metrics).
SATURATION = "saturation_fraction"
WEIGHT_NORM = "w_norm_max"


@dataclass
class Case:
    """One scenario on one model, loaded once (``raw`` has the model's keys applied)."""

    group: str  # training, held_out or drift
    label: str  # the scenario: config stem and rows
    model: str
    path: Path
    raw: dict
    lines: dict
    rows: list[int] | None
    weight: float
    seeds: list[int] = field(default_factory=list)


def scenario_label(config: str, rows: list[int] | None) -> str:
    """``sine_sweep[3,6]`` (``sine_sweep`` for every row)."""
    stem = Path(config).stem
    return stem if rows is None else f"{stem}[{','.join(map(str, rows))}]"


def model_overlays(models: list[str], configs_dir: Path) -> list[tuple[str, Any]]:
    """``(label, overlay)`` of every model (``nominal``: None); an ensemble is its members.
    Unknown names: the registry's one line with "did you mean"."""
    out: list[tuple[str, Any]] = []
    for name in models:
        if name == NOMINAL:
            out.append((NOMINAL, None))
            continue
        ens = registry.load_ensemble(name, configs_dir)
        members = ens[2] if ens is not None else [(None, *registry.load(name, configs_dir))]
        for label, _path, ov in members:
            out.append((label or ov.name, ov))
    return out


def _apply_model(raw: dict, ov: Any, stem: str) -> None:
    if ov is not None:
        for k, v in scoped_values(ov.values, dict(ov.only), stem).items():
            set_path(raw, k, v)


def make_cases(cfg: TuningConfig, source: Path, configs_dir: Path = Path("configs")) -> list[Case]:
    """Every (scenario, model) of training, held-out and the drift constraint."""
    base = Path(source).parent
    groups: list[tuple[str, str, Scenario | WeightGrowth, list[str]]] = [
        *(("training", f"training.{i}", s, s.models) for i, s in enumerate(cfg.training)),
        *(("held_out", f"held_out.{i}", s, s.models) for i, s in enumerate(cfg.held_out)),
    ]
    if cfg.constraints.weight_growth is not None:
        wg = cfg.constraints.weight_growth
        groups.append(("drift", "constraints.weight_growth", wg, [NOMINAL]))
    labels = [scenario_label(s.config, s.rows) for _, _, s, _ in groups]
    cases = []
    for (group, where, s, models), label in zip(groups, labels, strict=True):
        if labels.count(label) > 1 and getattr(s, "set", None):  # the same scenario, set apart
            label += " (" + ", ".join(f"{k.rsplit('.', 1)[-1]}={v}" for k, v in s.set.items()) + ")"
        try:
            path = resolve_config(s.config, base)
        except ConfigError:
            near = difflib.get_close_matches(
                s.config, [p.stem for p in CATALOGUE_DIR.glob("*.yaml")], n=1
            )
            hint = (
                f"; did you mean {near[0]!r}?" if near else " (neither a file nor a catalogue stem)"
            )
            raise ConfigError(
                [f"{source}: {where}.config: {s.config}: no such experiment config{hint}"]
            ) from None
        raw0, lines = load_yaml(path)
        for model, ov in model_overlays(models, configs_dir):
            raw = copy.deepcopy(raw0)
            _apply_model(raw, ov, path.stem)
            for k, v in s.set.items():
                try:
                    set_path(raw, k, v)
                except PathError as exc:
                    raise ConfigError([f"{source}: {where}.set.{k}: {exc}"]) from None
            weight = getattr(s, "weight", 1.0)
            cases.append(Case(group, label, model, path, raw, lines, s.rows, weight))
    return cases


def _why(exc: Exception) -> str:
    """The first problem of a ConfigError (or a PathError's text) on one line."""
    problems = getattr(exc, "problems", None) or [str(exc)]
    return " ".join(str(problems[0]).split())


def case_runs(case: Case, controller: dict[str, Any], exp_values: dict[str, Any]) -> list[Run]:
    """The case's runs (its ``rows``) with ``controller`` as the only one and the design
    and DOB values set; seeds pinned once :attr:`Case.seeds` is filled."""
    raw = copy.deepcopy(case.raw)
    raw["controllers"] = [controller]
    for k, v in exp_values.items():
        set_path(raw, k, v)
    runs = expand(raw, str(case.path), case.lines, experiment=f"{case.label}@{case.model}")
    if case.rows is not None:
        bad = [i for i in case.rows if i >= len(runs)]
        if bad:
            raise ConfigError(
                [f"{case.path}: rows {bad}: the sweep has {len(runs)} points (0-{len(runs) - 1})"]
            )
        runs = [runs[i] for i in case.rows]
    if case.seeds:
        runs = [dataclasses.replace(r, noise_seed=s) for r, s in zip(runs, case.seeds, strict=True)]
    return runs


@dataclass
class TuneEvaluation:
    """One point: values (None: the baseline), J, per-model J_m, penalties, per-run rows."""

    values: dict[str, float] | None
    objective: float
    per_model: dict[str, float]
    penalties: dict[str, float]
    rows: pd.DataFrame
    wall_s: float
    n_failed: int


@dataclass
class TuneEvaluator(BestSoFar):
    """Evaluates parameter vectors of a tuning on its training cases."""

    cfg: TuningConfig
    source: Path
    scratch: Path
    jobs: int = 1
    scheduler: str | None = None
    configs_dir: Path = Path("configs")
    budget: int | None = None
    on_eval: Callable[[TuneEvaluation, TuneEvaluation], None] | None = None
    cases: list[Case] = field(init=False)
    base: dict[str, Any] = field(init=False)
    history: list[dict[str, Any]] = field(init=False, default_factory=list)
    best: TuneEvaluation | None = field(init=False, default=None)
    n_evals: int = field(init=False, default=0)
    baseline_w_norm: float | None = field(init=False, default=None)
    _margins: dict = field(init=False, default_factory=dict)

    def __post_init__(self) -> None:
        self.base = base_controller(self.cfg.controller)
        self.cases = make_cases(self.cfg, self.source, self.configs_dir)
        exp_keys = [k for k in self.cfg.parameters if is_experiment_key(k)]
        for c in self.cases:  # the baseline's seeds, for every point (common random numbers)
            try:
                runs = case_runs(c, self.base, {})
            except ConfigError as exc:
                raise ConfigError(
                    [
                        f"{self.source}: {c.group} {c.label} on {c.model} (with its set:): {_why(exc)}"
                    ]
                ) from None
            c.seeds = [r.noise_seed for r in runs]
            for key in exp_keys:
                for bound in self.cfg.parameters[key].bounds:
                    try:
                        case_runs(c, self.base, {key: bound})
                    except (ConfigError, PathError) as exc:
                        raise ConfigError(
                            [f"{self.source}: parameters.{key}: bound {bound:g} in {c.label}: "
                             f"{_why(exc)}"]
                        ) from None  # fmt: skip
        shutil.rmtree(self.scratch, ignore_errors=True)

    def runs_at(self, values: dict[str, float] | None, groups: tuple[str, ...]) -> list[list[Run]]:
        """Each case's runs at ``values`` (None: the baseline); [] where refused."""
        ctrl_v, exp_v = split_values(values or {})
        ctrl = tuned_controller(self.base, ctrl_v)
        out = []
        for c in self.cases:
            if c.group not in groups:
                out.append([])
                continue
            try:
                out.append(case_runs(c, ctrl, exp_v))
            except ConfigError:
                out.append([])
        return out

    def simulate_many(
        self, points: list[dict[str, float] | None], groups: tuple[str, ...]
    ) -> list[pd.DataFrame]:
        """Per point one row per run of the cases in ``groups``: group, scenario, model, row,
        status, rmse_nm, max_error_nm and the constraint columns (NaN where absent)."""
        per_point = [self.runs_at(v, groups) for v in points]
        every = {r.key: r for rbc in per_point for rs in rbc for r in rs}
        frame = pd.DataFrame(columns=["run_key", "status"])
        if every:
            frame, _ = run_matrix(
                list(every.values()), self.scratch, jobs=self.jobs, scheduler=self.scheduler
            )
        need = {SATURATION: self.cfg.constraints.max_saturation_fraction,
                WEIGHT_NORM: self.cfg.constraints.weight_growth}  # fmt: skip
        for col, con in need.items():
            if con is not None and every and col not in frame:
                raise ConfigError(
                    [f"{self.source}: constraints: the runs report no {col!r} (a metric this "
                     "npmdm does not compute); remove the constraint"]
                )  # fmt: skip
        cols = ["status", "reason", "rmse_nm", "max_error_nm", SATURATION, WEIGHT_NORM]
        by_key = {
            k: {c: (row.get(c) if c in frame else np.nan) for c in cols}
            for k, (_, row) in zip(frame["run_key"], frame.iterrows(), strict=True)
        }
        out = []
        for rbc in per_point:
            recs = []
            for c, rs in zip(self.cases, rbc, strict=True):
                if c.group not in groups:
                    continue
                n = len(c.seeds)
                for i in range(n):
                    got = by_key.get(rs[i].key) if rs else None
                    got = got or {"status": "refused", "reason": "invalid values"}
                    recs.append({"group": c.group, "scenario": c.label, "model": c.model,
                                 "row": c.rows[i] if c.rows else i, "weight": c.weight,
                                 **{k: got.get(k, np.nan) for k in cols}})  # fmt: skip
            out.append(pd.DataFrame(recs))
        return out

    def margins_penalties(self, values: dict[str, float] | None) -> dict[str, float]:
        """Penalties of the positive-definite design and of the nominal loop's margins, on
        the first run of every training case (the design does not depend on the row)."""
        con, obj = self.cfg.constraints, self.cfg.objective
        _, exp_v = split_values(values or {})
        key = tuple(sorted(exp_v.items()))
        if key in self._margins:
            return self._margins[key]
        pen = {"positive_definite": 0.0, "gain_margin": 0.0, "phase_margin": 0.0}
        for c in self.cases:
            if c.group != "training" or not (con.positive_definite or con.margins):
                continue
            try:
                run = case_runs(c, self.base, exp_v)[0]
                sc = run.scenario
                design = make_design(sc)
            except Exception:  # noqa: BLE001 - an impossible design is a violated constraint
                pen["positive_definite"] = obj.constraint_penalty_log10 * 11.0
                continue
            if con.positive_definite and not lyapunov_ok(design):
                pen["positive_definite"] = obj.constraint_penalty_log10 * 11.0
            if con.margins is not None:  # an infinite margin (no crossover) holds
                m = constraint_margins(sc, run.ctrl, con.margins)
                gm, pm = (
                    0.0 if v == np.inf else O.penalty(v, lim, obj, upper=False)
                    for v, lim in ((m.gain_db, con.margins.gain_db),
                                   (m.phase_deg, con.margins.phase_deg))
                )  # fmt: skip
                pen["gain_margin"] = max(pen["gain_margin"], gm)
                pen["phase_margin"] = max(pen["phase_margin"], pm)
        self._margins[key] = pen
        return pen

    def score(self, rows: pd.DataFrame, values: dict[str, float] | None) -> tuple:
        """``(J, residuals, per-model J_m, penalties)`` of one point's training rows."""
        obj, con = self.cfg.objective, self.cfg.constraints
        train = rows[rows["group"] == "training"]
        per_model = {}
        pens: dict[str, float] = {}
        for model, g in train.groupby("model", sort=False):
            terms = []
            for _, s in g.groupby("scenario", sort=False):
                lr, lm = O.log_errors(s["rmse_nm"], s["max_error_nm"], s["status"] == "ok", obj)
                terms.append(O.Term(lr, lm, float(s["weight"].iloc[0])))
            pen = 0.0
            if con.max_saturation_fraction is not None:
                sat = pd.to_numeric(g[SATURATION], errors="coerce").max()
                pen = O.penalty(float(sat), con.max_saturation_fraction, obj)
                pens[f"saturation@{model}"] = pen
            per_model[model] = (terms, pen)
        glob = dict(self.margins_penalties(values))
        if con.weight_growth is not None:
            glob["weight_growth"] = self.growth_penalty(rows)
        j, res, scores = O.combine(per_model, glob, obj)
        return j, res, scores, {**pens, **glob}

    def growth_penalty(self, rows: pd.DataFrame) -> float:
        """``w_norm_max`` on the drift scenario over the baseline's, against ``max_ratio``."""
        drift = rows[rows["group"] == "drift"]
        w = float(pd.to_numeric(drift[WEIGHT_NORM], errors="coerce").max())
        if self.baseline_w_norm is None:
            base = self.simulate_many([None], ("drift",))[0]
            self.baseline_w_norm = float(pd.to_numeric(base[WEIGHT_NORM], errors="coerce").max())
        limit = self.cfg.constraints.weight_growth.max_ratio
        return O.penalty(w / self.baseline_w_norm, limit, self.cfg.objective)

    def evaluate_many(self, points: list[dict[str, float] | None], count: bool = True) -> list:
        """``[(TuneEvaluation, residuals)]`` of the points, simulated as one batch."""
        if count:
            self._check_budget(len(points))
        t0 = time.perf_counter()
        groups = ("training", "drift") if self.cfg.constraints.weight_growth else ("training",)
        frames = self.simulate_many(points, groups)
        wall = (time.perf_counter() - t0) / max(1, len(points))
        out = []
        for values, rows in zip(points, frames, strict=True):
            j, res, scores, pens = self.score(rows, values)
            n_failed = int((rows["status"] != "ok").sum())
            ev = TuneEvaluation(values, j, scores, pens, rows, wall, n_failed)
            if count:
                self._record(ev)
            out.append((ev, res))
        return out

    def evaluate(self, values: dict[str, float] | None, count: bool = True) -> tuple:
        return self.evaluate_many([values], count)[0]

    def _record(self, ev: TuneEvaluation) -> None:
        super()._record(
            ev,
            {"parameters": dict(ev.values or {}), "objective": ev.objective,
             "per_model": ev.per_model,
             "penalties": {k: v for k, v in ev.penalties.items() if v},
             "wall_s": round(ev.wall_s, 3), "failed_runs": ev.n_failed},
        )  # fmt: skip
