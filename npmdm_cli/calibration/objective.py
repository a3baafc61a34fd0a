"""The objective: a parameter vector -> runs (study executors) -> published cells -> residuals.

The objective of a calibration is the weighted mean of squared decimal log ratios,

.. math:: J(p) = \\frac{\\sum_i w_i \\log_{10}^2(s_i(p) / m_i)}{\\sum_i w_i},

over the training cells ``i`` (published value ``m_i``, simulated ``s_i``); the residual
vector handed to ``least_squares`` is ``sqrt(w_i / sum w) log10(s_i / m_i)``, so that its
squared norm is ``J``. A cell whose run failed (diverged, non-finite) counts as
``failed_penalty_log10``: a large penalty, never a crash.

Runs go through :func:`npmdm_cli.study.runner.run_matrix` (serial, numba threads with
``jobs``, or Dask with ``scheduler``) into a scratch folder. The sensor noise of every run
is pinned to the seed its experiment config gives without the free parameters (common
random numbers), so that ``sensor.noise_std_m`` scales one noise realisation and the
objective is a smooth function of it.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from npmdm_cli.calibration.config import (
    CalibrationConfig,
    FitExperiment,
    also_paths,
)
from npmdm_cli.calibration.plans import (
    Plan,
    _key,
    initial_values,
    plan,
    resolve_config,
    runs_for,
    to_values,
)
from npmdm_cli.calibration.protocol import (
    PROTOCOLS,
    Protocol,
    assert_train_only,
    check_training,
    published_cells,
    select_cells,
)
from npmdm_cli.config.errors import ConfigError
from npmdm_cli.config.overrides import param_path, scoped_values
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.published.compare import parse_tables
from npmdm_cli.study.runner import run_matrix

CELL_COLUMNS = [
    "table",
    "row",
    "controller",
    "metric",
    "published",
    "simulated",
    "ratio",
    "split",
    "weight",
    "experiment",
]


class BudgetExhausted(Exception):
    """The optimiser asked for more evaluations than ``optimiser.max_evaluations``."""


class BestSoFar:
    """The optimiser's side of an evaluator (calibration and tuning alike): the budget, the
    history and best point, and the two calls scipy makes at unit coordinates.

    The evaluator has ``cfg``, ``budget``, ``n_evals``, ``history``, ``best``, ``on_eval``
    and ``evaluate(values) -> (evaluation, residuals)``.
    """

    def _check_budget(self, n: int) -> None:
        """Raise :class:`BudgetExhausted` before ``n`` more counted evaluations would pass it."""
        if self.budget is not None and self.n_evals + n > self.budget:
            raise BudgetExhausted

    def _record(self, ev: Any, entry: dict[str, Any]) -> None:
        """Count ``ev``, append ``entry`` to the history, keep the best, call ``on_eval``."""
        self.n_evals += 1
        self.history.append({"evaluation": self.n_evals, **entry})
        if self.best is None or ev.objective < self.best.objective:
            self.best = ev
        if self.on_eval:
            self.on_eval(ev, self.best)

    def residuals(self, z: np.ndarray) -> np.ndarray:
        """Residual vector at unit coordinates ``z`` (what ``least_squares`` calls)."""
        return self.evaluate(to_values(self.cfg, z))[1]

    def objective(self, z: np.ndarray) -> float:
        """Objective at unit coordinates ``z`` (what ``differential_evolution`` calls)."""
        return self.evaluate(to_values(self.cfg, z))[0].objective


@dataclass
class Evaluation:
    """One evaluation: values, objective, cells and wall time."""

    values: dict[str, float]
    objective: float
    cells: pd.DataFrame
    wall_s: float
    n_failed: int


@dataclass
class Evaluator(BestSoFar):
    """Builds the training (and hold-out) plans of a calibration and evaluates vectors."""

    cfg: CalibrationConfig
    source: Path
    scratch: Path
    jobs: int = 1
    scheduler: str | None = None
    published: pd.DataFrame | None = None
    budget: int | None = None
    on_eval: Callable[[Evaluation, Evaluation], None] | None = None
    #: A fold's protocol (:func:`npmdm_cli.calibration.folds.fold_protocol`); default the
    #: config's.
    split: Protocol | None = None
    protocol: Protocol = field(init=False)
    #: The reason of the latest failed run (or refused values), for the outcome's message.
    last_failure: str = field(default="", init=False)
    train: list[Plan] = field(init=False)
    history: list[dict[str, Any]] = field(init=False, default_factory=list)
    best: Evaluation | None = field(init=False, default=None)
    n_evals: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self.protocol = self.split or PROTOCOLS[self.cfg.protocol]
        self.published = published_cells() if self.published is None else self.published
        base = Path(self.source).parent
        self.train = []
        for i, spec in enumerate(self.cfg.experiments):
            where = f"{self.source}: experiments.{i}"
            cells = self._select(spec, where)
            check_training(self.protocol, cells, where)
            cells = cells.assign(
                split="train",
                weight=[
                    spec.weight * self.cfg.objective.metric_weights.get(m, 1.0)
                    for m in cells["metric"]
                ],
            )
            free = [
                param_path(k)
                for k, p in self.cfg.parameters.items()
                if p.only is None or spec.config in p.only
            ]
            p = plan(resolve_config(spec.config, base), cells, free)
            p.label = spec.config
            self.train.append(p)
        self._check_bounds()
        shutil.rmtree(self.scratch, ignore_errors=True)

    def _select(self, spec: FitExperiment, where: str) -> pd.DataFrame:
        return select_cells(
            spec.tables, spec.controllers, spec.metrics, spec.rows, where, self.published
        )

    def _check_bounds(self) -> None:
        """Every parameter at each bound (others at their start) must make valid configs."""
        start = initial_values(self.cfg)
        for key, spec in self.cfg.parameters.items():
            for bound in spec.bounds:
                for p in self.train:
                    try:
                        runs_for(
                            p,
                            self.values_for(
                                p, {**start, key: int(bound) if spec.integer else bound}
                            ),
                        )
                    except ConfigError as exc:
                        raise ConfigError(
                            [f"{self.source}: parameters.{key}: bound {bound:g}: {exc.problems[0]}"]
                        ) from None

    def values_for(self, p: Plan, values: dict[str, float]) -> dict[str, float]:
        """The values that apply to plan ``p``, by config path, after the config's
        ``fixed`` settings (which apply to every plan).

        Training plans get the keys whose ``only`` names them; hold-out plans (no label)
        get every plain key, and a tagged key ``PATH@TAG`` where its ``only`` names the
        hold-out experiment's config stem (:func:`npmdm_cli.config.overrides.scoped_values`).
        """
        only = {k: p_.only for k, p_ in self.cfg.parameters.items()}
        if p.label:
            scoped = scoped_values(values, only, p.label)
        else:
            scoped = scoped_values(values, only, p.path.stem, scope_plain=False)
        for key, paths in also_paths(self.cfg).items():
            if key in scoped:
                scoped.update((a, scoped[key]) for a in paths)
        return {**self.cfg.fixed, **scoped}

    def holdout_plans(self, configs_dir: Path | None = None) -> list[Plan]:
        """Plans of the protocol's hold-out experiments, with their hold-out cells only."""
        plans = []
        for stem in self.protocol.holdout_experiments:
            path = (configs_dir / f"{stem}.yaml") if configs_dir else resolve_config(stem, Path())
            raw, _ = load_yaml(path)
            tables = parse_tables(raw.get("table"))
            pub = self.published
            cells = pub[pub["table"].isin(tables)]
            split = [
                self.protocol.split(t, c)
                for t, c in zip(cells["table"], cells["controller"], strict=True)
            ]
            cells = cells.assign(split=split, weight=0.0)
            cells = cells[cells["split"] == "holdout"]
            if len(cells):
                plans.append(
                    plan(path, cells, [param_path(k) for k in self.cfg.parameters], strict=False)
                )
        return plans

    def simulate(self, plans: list[Plan], values: dict[str, float]) -> tuple[pd.DataFrame, int]:
        """Cells of ``plans`` simulated at ``values``: (CELL_COLUMNS frame, failed runs).

        A cell whose run failed, or whose values the schema refuses, is NaN.
        """
        return self.simulate_many(plans, [values])[0]

    def simulate_many(
        self, plans: list[Plan], points: list[dict[str, float]]
    ) -> list[tuple[pd.DataFrame, int]]:
        """:meth:`simulate` at several points as one batch of runs.

        The runs of every point go to :func:`run_matrix` together (a run shared by two points,
        e.g. of an experiment a parameter does not reach, runs once), so the parallel kernel
        balances them across workers instead of waiting for the slowest run of each point.
        """
        per_point = []
        every: dict[str, Any] = {}
        for values in points:
            runs_by_plan = []
            for p in plans:
                try:
                    runs_by_plan.append(runs_for(p, self.values_for(p, values)))
                except ConfigError as exc:
                    runs_by_plan.append([])
                    msg = str(exc.problems[0]) if exc.problems else ""
                    self.last_failure = " ".join(msg.split())
            per_point.append(runs_by_plan)
            # only the runs a cell needs: a `rows` selection leaves the others out
            every.update(
                (rs[i].key, rs[i])
                for p, rs in zip(plans, runs_by_plan, strict=True)
                if rs
                for i in sorted(set(p.cell_run))
            )
        by_key: dict[str, tuple[str, float, float]] = {}
        if every:
            frame, _ = run_matrix(
                list(every.values()), self.scratch, jobs=self.jobs, scheduler=self.scheduler
            )
            cols = zip(
                frame["run_key"],
                frame["status"],
                frame["max_error_nm"],
                frame["rmse_nm"],
                strict=True,
            )
            by_key = {k: (s, float(a), float(b)) for k, s, a, b in cols}
            reasons = frame.loc[frame["status"] != "ok", "reason"]
            if len(reasons):
                self.last_failure = str(reasons.iloc[0])
        return [self._cells(plans, rbp, by_key) for rbp in per_point]

    @staticmethod
    def _cells(
        plans: list[Plan], runs_by_plan: list[list], by_key: dict[str, tuple[str, float, float]]
    ) -> tuple[pd.DataFrame, int]:
        """One point's cells from the batch's results; (frame, failed runs)."""
        missing = ("failed", np.nan, np.nan)
        n_failed = sum(len(p.seeds) for p, rs in zip(plans, runs_by_plan, strict=True) if not rs)
        n_failed += sum(
            by_key.get(rs[i].key, missing)[0] != "ok"
            for p, rs in zip(plans, runs_by_plan, strict=True)
            if rs
            for i in set(p.cell_run)
        )
        rows = []
        for p, rs in zip(plans, runs_by_plan, strict=True):
            for (_, c), i in zip(p.cells.iterrows(), p.cell_run, strict=True):
                status, mx, rms = by_key.get(rs[i].key, missing) if rs else missing
                sim = (mx if c["metric"] == "max_error_nm" else rms) if status == "ok" else np.nan
                pub = float(c["value"])
                rows.append([*_key(c), pub, sim, sim / pub, c["split"], float(c["weight"]), p.name])
        return pd.DataFrame(rows, columns=CELL_COLUMNS), int(n_failed)

    def residuals_of(self, cells: pd.DataFrame) -> np.ndarray:
        """``sqrt(w_i / sum w) log10(ratio_i)``; failed cells get the penalty."""
        assert_train_only(
            self.protocol,
            zip(cells["table"], cells["row"], cells["controller"], cells["metric"], strict=True),
        )
        w = cells["weight"].to_numpy(dtype=float)
        ratio = cells["ratio"].to_numpy(dtype=float)
        good = np.isfinite(ratio) & (ratio > 0)
        logr = np.where(
            good, np.log10(np.where(good, ratio, 1.0)), self.cfg.objective.failed_penalty_log10
        )
        return np.sqrt(w / w.sum()) * logr

    def evaluate(
        self, values: dict[str, float], count: bool = True
    ) -> tuple[Evaluation, np.ndarray]:
        """Simulate the training cells at ``values``; record history and the best point."""
        return self.evaluate_many([values], count)[0]

    def evaluate_many(
        self, points: list[dict[str, float]], count: bool = True
    ) -> list[tuple[Evaluation, np.ndarray]]:
        """:meth:`evaluate` at several points, simulated as one batch (:meth:`simulate_many`).

        Counted points are checked against the budget before anything runs (all or none)
        and enter the history in order, each with the batch's wall time shared equally.
        """
        if count:
            self._check_budget(len(points))
        t0 = time.perf_counter()
        batch = self.simulate_many(self.train, points)
        wall = (time.perf_counter() - t0) / max(1, len(points))
        out = []
        for values, (cells, n_failed) in zip(points, batch, strict=True):
            res = self.residuals_of(cells)
            ev = Evaluation(values, float(res @ res), cells, wall, n_failed)
            if count:
                self._record(ev)
            out.append((ev, res))
        return out

    def _record(self, ev: Evaluation) -> None:
        super()._record(
            ev,
            {
                "parameters": dict(ev.values),
                "objective": ev.objective,
                "wall_s": round(ev.wall_s, 3),
                "failed_runs": ev.n_failed,
            },
        )
