"""Train / hold-out protocols: which published cells may enter an objective.

Four protocols:

``machine``
    Training: the PI-SFC and ``old_mrac_machine`` columns of Tables 4-9 (Sections 5.1.1 and
    5.1.2: the controllers that existed on the machine before the thesis). Hold-out: every
    ``new_mrac``, ``mrac_un``, ``dfmrac`` and ``dfmrac_un`` cell of Tables 4-9 and every
    cell of Tables 14-19 (Appendix A.3): the thesis's own controllers and the tests the fit
    never sees.
``machine_baseline``
    Training: the baseline columns (PI-SFC, ``old_mrac_machine``) of every machine table,
    Tables 4-9 and 14-19; hold-out: every adaptive column. For what no baseline column can
    tell apart from the controller (the reference profiles and metric windows the thesis
    leaves open), fitted before any adaptive cell is judged.
``machine_all``
    Training: every column of every machine table. Meant for a cross-validation
    (``cross_validation`` in the calibration config): each fold's fit trains on the other
    folds only and predicts its fold, so the scores are out-of-sample even though the
    final fit, the model ``--model`` runs, sees every cell.
``thesis_simulation``
    Training: the thesis's simulated results, Tables 2, 3 and 13 (Chapter 4, Appendix A.2)
    and Figure 60 (Chapter 6: DFMRAC with the classical DOB 40.24 nm max / 7.33 nm RMSE,
    with the SNR-DOB 27.22 / 5.83 nm; :data:`FIGURE60`). Hold-out: every machine cell
    (Tables 4-9 and 14-19), which asks whether the simulation model explains Chapter 5.

A hold-out cell in a calibration config is a config error (:func:`check_training`); the
objective re-checks every cell it is about to sum (:func:`assert_train_only`) and raises
:class:`ProtocolViolation` if a hold-out cell ever reaches it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

import pandas as pd

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.published.tables import load_published

NEW_COLUMNS = ("new_mrac", "mrac_un", "dfmrac", "dfmrac_un")
OLD_COLUMNS = ("pi_sfc", "old_mrac_machine")
CHAPTER5 = (4, 5, 6, 7, 8, 9)
APPENDIX_A3 = (14, 15, 16, 17, 18, 19)
SIMULATION = (2, 3, 13, "fig60")
#: The experiment groups of Chapter 5 and Appendix A.3: the folds of a cross-validation
#: (:mod:`npmdm_cli.calibration.folds`).
FOLDS: dict[str, tuple[int, ...]] = {
    "t45": (4, 5),
    "t67": (6, 7),
    "t89": (8, 9),
    "t1415": (14, 15),
    "t1617": (16, 17),
    "t1819": (18, 19),
}
#: Tables of the thesis's headline reductions: 1 mm sines up to 2 Hz, steps up to 5 mm/s.
HIGH_MOTION = (8, 9, 18, 19)

#: Figure 60 (Chapter 6 outlook): DFMRAC with the classical DOB and with the SNR-DOB, as
#: read from the thesis's text at the figure; matched to ``configs/snr_dob_fig60.yaml``,
#: which sweeps ``dob.kind`` (the row key here).
FIGURE60 = (
    ("classical", "max_error_nm", 40.24),
    ("classical", "rmse_nm", 7.33),
    ("snr", "max_error_nm", 27.22),
    ("snr", "rmse_nm", 5.83),
)

KEY = ("table", "row", "controller", "metric")
Cell = tuple  # (table, row, controller, metric)


class ProtocolViolation(RuntimeError):
    """A hold-out (or out-of-protocol) cell reached the objective: a bug, never user input."""


@dataclass(frozen=True)
class Protocol:
    """A split of the published cells; ``holdout_experiments`` simulate the hold-out."""

    name: str
    train_tables: tuple
    train_controllers: tuple[str, ...] | None  # None: every column
    holdout_tables: tuple
    holdout_controllers_in_train_tables: tuple[str, ...]
    holdout_experiments: tuple[str, ...]

    def split(self, table: int | str, controller: str) -> str | None:
        """``"train"``, ``"holdout"`` or None (the cell is outside this protocol)."""
        if table in self.train_tables:
            if self.train_controllers is None or controller in self.train_controllers:
                return "train"
            if controller in self.holdout_controllers_in_train_tables:
                return "holdout"
            return None
        if table in self.holdout_tables:
            return "holdout"
        return None


_MACHINE_CONFIGS = (
    "sine_sweep",
    "table06_07_sine_frequency_100nm",
    "table08_09_sine_frequency_1mm",
    "table14_15_sine_amplitudes",
    "table16_17_double_steps",
    "table16_17_multi_step",
    "table18_19_velocity_sweep",
)

PROTOCOLS: dict[str, Protocol] = {
    "machine": Protocol(
        name="machine",
        train_tables=CHAPTER5,
        train_controllers=OLD_COLUMNS,
        holdout_tables=APPENDIX_A3,
        holdout_controllers_in_train_tables=NEW_COLUMNS,
        holdout_experiments=_MACHINE_CONFIGS,
    ),
    "machine_baseline": Protocol(
        name="machine_baseline",
        train_tables=CHAPTER5 + APPENDIX_A3,
        train_controllers=OLD_COLUMNS,
        holdout_tables=(),
        holdout_controllers_in_train_tables=NEW_COLUMNS,
        holdout_experiments=_MACHINE_CONFIGS,
    ),
    "machine_all": Protocol(
        name="machine_all",
        train_tables=CHAPTER5 + APPENDIX_A3,
        train_controllers=None,
        holdout_tables=(),
        holdout_controllers_in_train_tables=(),
        holdout_experiments=_MACHINE_CONFIGS,
    ),
    "thesis_simulation": Protocol(
        name="thesis_simulation",
        train_tables=SIMULATION,
        train_controllers=None,
        holdout_tables=CHAPTER5 + APPENDIX_A3,
        holdout_controllers_in_train_tables=(),
        holdout_experiments=_MACHINE_CONFIGS,
    ),
}


@lru_cache(maxsize=1)
def _cells() -> pd.DataFrame:
    pub = load_published()
    pub = pub[["table", "metric", "row_label", "row_key", "row_value", "controller", "value"]]
    pub = pub.astype({"table": object})
    fig = pd.DataFrame(
        [
            {
                "table": "fig60",
                "metric": metric,
                "row_label": kind,
                "row_key": "dob.kind",
                "row_value": float("nan"),
                "controller": "dfmrac",
                "value": value,
            }
            for kind, metric, value in FIGURE60
        ]
    )
    return pd.concat([pub, fig], ignore_index=True)


def published_cells() -> pd.DataFrame:
    """Every published cell (Tables 2-9, 13-19 and :data:`FIGURE60`), a fresh copy."""
    return _cells().copy()


def select_cells(
    tables: Iterable,
    controllers: Iterable[str],
    metrics: Iterable[str] | None,
    rows: Iterable[str] | None,
    where: str,
    cells: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """The published cells a selection names; a selection naming no cell is a ConfigError.

    Every table, controller (per table), metric (per table) and row label must exist.
    """
    cells = published_cells() if cells is None else cells
    if metrics is None:
        metrics = sorted(set(cells[cells["table"].isin(list(tables))]["metric"]))
    problems: list[str] = []
    chosen = []
    for t in tables:
        in_t = cells[cells["table"] == t]
        if in_t.empty:
            known = sorted({str(x) for x in cells["table"]})
            problems.append(f"{where}: table {t}: no published cells (tables: {', '.join(known)})")
            continue
        for c in controllers:
            if c not in set(in_t["controller"]):
                have = sorted(set(in_t["controller"]))
                problems.append(f"{where}: table {t} has no {c!r} column (columns: {have})")
        sel = in_t[in_t["controller"].isin(list(controllers)) & in_t["metric"].isin(list(metrics))]
        if rows is not None:
            missing = [r for r in rows if r not in set(in_t["row_label"])]
            if missing and len(missing) == len(list(rows)):
                problems.append(f"{where}: table {t} has no rows {missing}")
            sel = sel[sel["row_label"].isin(list(rows))]
        chosen.append(sel)
    have_metrics = set(cells[cells["table"].isin(list(tables))]["metric"])
    for m in metrics:
        if m not in have_metrics:
            problems.append(f"{where}: tables {list(tables)} have no {m} cells")
    if rows is not None and not problems:
        found = set(pd.concat(chosen)["row_label"]) if chosen else set()
        missing = [r for r in rows if r not in found]
        if missing:
            problems.append(f"{where}: rows {missing} exist in none of the tables")
    if problems:
        raise ConfigError(problems)
    return pd.concat(chosen, ignore_index=True)


def check_training(protocol: Protocol, cells: pd.DataFrame, where: str) -> None:
    """ConfigError (one line) if a selected cell is hold-out or outside the protocol."""
    for _, c in cells.iterrows():
        split = protocol.split(c["table"], c["controller"])
        if split == "train":
            continue
        what = "is a hold-out cell" if split == "holdout" else "is not a training cell"
        raise ConfigError(
            [
                f"{where}: table {c['table']} {c['controller']} {c['metric']} "
                f"(row {c['row_label']}) {what} of protocol {protocol.name!r}"
            ]
        )


def assert_train_only(protocol: Protocol, keys: Iterable[Cell]) -> None:
    """Raise :class:`ProtocolViolation` unless every ``(table, row, controller, metric)``
    is a training cell of ``protocol``. The objective calls this before every sum."""
    bad = [k for k in keys if protocol.split(k[0], k[2]) != "train"]
    if bad:
        raise ProtocolViolation(f"protocol {protocol.name!r}: non-training cells {bad[:3]}")
