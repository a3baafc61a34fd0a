"""The thesis's conclusions as checkable statements with numbers (:data:`CLAIMS`).

Each claim computes one statistic twice: from the published tables (``published``) and from
the simulated runs (``simulated``), with the same formula, and says whether the simulation
agrees with the thesis on it (``holds``). Nothing here is tuned to make a claim hold; the
criterion is fixed before looking at the simulation and is two-sided: the simulated
statistic is within :data:`TOLERANCE_POINTS` (20) percentage points of the one computed from
the published tables, above or below, for a claimed reduction and for a bound claim ("no
significant difference": :func:`bound_verdict`) alike. A claim with no published number
(reduced controllers, weight drift, SNR-DOB) is judged on its text's criterion, in both columns.

``at_least`` is the one-sided criterion beside it: a claimed reduction of ``~X %`` (the
thesis's text) at least ``X - 20`` points, so a simulated 97.6 % meets it for a published
70.4 %; a bound claim's text bar on the simulated value, whatever the published one.

:func:`npmdm_cli.published.evaluation.evaluate` computes them from a results folder;
:func:`npmdm_cli.report.claims.write_claims` writes ``claims.csv``. The claims read from
published table cells (:attr:`Claim.tables`) can also be computed from simulated values
given cell by cell (:class:`SimulatedCells`, e.g. a cross-validation's out-of-fold
predictions), with the same formulas.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from npmdm_cli.published.cell_source import SimulatedCells
from npmdm_cli.published.cell_source import published as _published
from npmdm_cli.util.npz import load_npz

if TYPE_CHECKING:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

#: Half-width of a reduction claim's two-sided band, in percentage points.
TOLERANCE_POINTS = 20.0


def within_points(simulated: float, published: float, tol: float = TOLERANCE_POINTS) -> bool:
    """A reduction claim's two-sided criterion: ``|simulated - published| <= tol`` points."""
    return bool(abs(simulated - published) <= tol + 1e-9)  # 1e-9: the edges inside


def bound_verdict(what: str, simulated: float, published: float, bound: float) -> dict:
    """A bound claim's verdicts and criterion: the thesis says ``what <= bound`` (in %).

    ``holds`` (two-sided) is the reductions' rule: the simulated statistic within
    :data:`TOLERANCE_POINTS` of the published one, so the simulation reproduces the thesis's
    own figure (a published figure past the bar can be reproduced, and then the claim's text
    is not what the tables show); ``at_least`` (one-sided) is the text's bar on the simulated
    value. The criterion names both and says whether the published value meets the bar.
    """
    lo, hi = published - TOLERANCE_POINTS, published + TOLERANCE_POINTS
    pub_ok = bool(published <= bound)
    return {
        "criterion": f"{what}: simulated within +-{TOLERANCE_POINTS:.0f} points of the published "
        f"{published:.1f} % ({lo:.1f} to {hi:.1f} %); text: <= {bound:.0f} %, which the "
        f"published value {'meets' if pub_ok else 'misses'}",
        "holds": within_points(simulated, published),
        "at_least": bool(simulated <= bound),
    }


NEW = ("new_mrac", "mrac_un", "dfmrac", "dfmrac_un")
OLD = ("pi_sfc", "old_mrac_machine")


@dataclass(frozen=True)
class Claim:
    """One statement: its text, where the thesis makes it, and how it is computed.

    ``needs`` names the catalogue experiments whose results the computation reads; a
    claim is evaluated only when all of them are under the results root. ``not_cells``
    says why a claim reads no published table cell (traces, presets or a figure that no
    table holds); such a claim takes only a results folder.
    """

    text: str
    source: str
    compute: Callable[[Path | SimulatedCells], dict]
    needs: tuple[str, ...] = ()
    not_cells: str = ""

    @property
    def tables(self) -> tuple[int, ...]:
        """The published tables whose cells the claim reads (empty: not cell-based)."""
        return tuple(getattr(self.compute, "tables", ()))


def _simulated(source, experiment: str, table: int, metric: str, row_key: str | None):
    """A table's simulated metric from ``source``: a results folder (its experiment's
    ``runs.csv``) or :class:`SimulatedCells` (the table's cells)."""
    if isinstance(source, SimulatedCells):
        return source.table(table, metric)
    return _sim_table(Path(source), experiment, metric, row_key)


def _sim_table(root: Path, experiment: str, metric: str, row_key: str | None) -> pd.DataFrame:
    """Simulated metric: rows the swept ``row_key`` value (or one row), columns presets."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    path = root / experiment / "runs.csv"
    if not path.exists():
        raise FileNotFoundError(f"{path} (run `npmdm reproduce` first)")
    runs = pd.read_csv(path)
    runs = runs[runs["status"] == "ok"]
    if row_key is None:
        return runs.groupby("preset")[metric].first().to_frame().T
    return runs.pivot_table(index=row_key, columns="preset", values=metric, aggfunc="first")


def _pub_table(table: int, metric: str) -> pd.DataFrame:
    """Published metric of a table whose rows vary a key: rows its value, columns presets."""
    pub = _published()
    pub = pub[(pub["table"] == table) & (pub["metric"] == metric) & (pub["row_key"] != "")]
    return pub.pivot_table(index="row_value", columns="controller", values="value", aggfunc="first")


def _reduction(t: pd.DataFrame, rows: Callable[[pd.Index], np.ndarray], new, ref) -> float:
    """Mean over the selected rows and the ``new`` columns of ``1 - new / mean(ref)``, in %."""
    t = t[rows(t.index.to_numpy(dtype=float))]
    ref_mean = t[list(ref)].mean(axis=1)
    red = 1.0 - t[list(new)].div(ref_mean, axis=0)
    return float(100.0 * red.to_numpy().mean())


def _round_index(t: pd.DataFrame) -> pd.DataFrame:
    t = t.copy()
    t.index = np.round(t.index.to_numpy(dtype=float), 12)
    return t


def reduction_claim(
    experiment: str, table: int, metric: str, row_key: str, rows, new, ref, claimed: float
) -> Callable[[Path], dict]:
    def compute(root: Path | SimulatedCells) -> dict:
        pub = _reduction(_round_index(_pub_table(table, metric)), rows, new, ref)
        sim = _reduction(
            _round_index(_simulated(root, experiment, table, metric, row_key)), rows, new, ref
        )
        if not np.isfinite(sim):
            raise ValueError(f"{experiment}: simulated table has missing cells (failed runs)")
        tol = TOLERANCE_POINTS
        return {
            "published": round(pub, 1),
            "simulated": round(sim, 1),
            "criterion": f"simulated reduction within +-{tol:.0f} points of the published "
            f"{pub:.1f} % ({pub - tol:.1f} to {pub + tol:.1f} %); text claims ~{claimed:.0f} %",
            "holds": within_points(sim, pub, tol),
            "at_least": bool(sim >= claimed - tol),
        }

    compute.tables = (table,)
    return compute


def spread_claim(experiment, table, metric, row_key, rows, bound) -> Callable[[Path], dict]:
    """Largest relative spread (max - min) / mean across controllers over the selected rows."""

    def stat(t: pd.DataFrame) -> float:
        t = t[rows(t.index.to_numpy(dtype=float))]
        cols = [c for c in (*OLD, *NEW) if c in t.columns]
        v = t[cols]
        spread = (v.max(axis=1, skipna=False) - v.min(axis=1, skipna=False)) / v.mean(
            axis=1, skipna=False
        )
        if spread.isna().any():
            raise ValueError(f"{experiment}: simulated table has missing cells (failed runs)")
        return float(spread.max() * 100.0)

    def compute(root: Path | SimulatedCells) -> dict:
        pub = stat(_round_index(_pub_table(table, metric)))
        sim = stat(_round_index(_simulated(root, experiment, table, metric, row_key)))
        return {
            "published": round(pub, 1),
            "simulated": round(sim, 1),
            **bound_verdict("largest spread between controllers", sim, pub, bound),
        }

    compute.tables = (table,)
    return compute


UN_EXPERIMENTS = (
    ("sine_sweep", 4, "max_error_nm", "reference.amplitude_m"),
    ("sine_sweep", 5, "rmse_nm", "reference.amplitude_m"),
    ("table06_07_sine_frequency_100nm", 6, "max_error_nm", "reference.frequency_hz"),
    ("table06_07_sine_frequency_100nm", 7, "rmse_nm", "reference.frequency_hz"),
    ("table08_09_sine_frequency_1mm", 8, "max_error_nm", "reference.frequency_hz"),
    ("table08_09_sine_frequency_1mm", 9, "rmse_nm", "reference.frequency_hz"),
    ("table18_19_velocity_sweep", 18, "max_error_nm", "reference.v_max_m_s"),
    ("table18_19_velocity_sweep", 19, "rmse_nm", "reference.v_max_m_s"),
)


#: The unknown-input-matrix laws and the laws they extend (Ch. 4).
UN_PAIRS = (("mrac_un", "new_mrac"), ("dfmrac_un", "dfmrac"))

#: Largest relative difference ``|un / base - 1|`` below which two laws' cells are the same
#: figure: the published tables print three to four significant digits.
INDISTINGUISHABLE = 1e-3


def un_gap(tables: list[pd.DataFrame]) -> float:
    """Largest ``|un / base - 1|`` over the cells of ``tables`` and :data:`UN_PAIRS` where it
    is finite (a base cell of 0 or a failed run's NaN left out); NaN if there is none."""
    ratios = [(t[u] / t[b]).to_numpy(float) for t in tables for u, b in UN_PAIRS]
    gaps = np.abs(np.concatenate(ratios) - 1.0)
    gaps = gaps[np.isfinite(gaps)]
    return float(gaps.max()) if gaps.size else float("nan")


def differ_by(gap: float) -> str:
    """``by up to 0.1 relative``; at most :data:`INDISTINGUISHABLE`: ``by at most 4.5e-05
    relative: the simulation cannot tell them apart`` (the 'un' and reduced claims' notes)."""
    if not np.isfinite(gap):
        return "by a gap not computed (no finite pair of cells)"
    if gap <= INDISTINGUISHABLE:
        return f"by at most {gap:.2g} relative: the simulation cannot tell them apart"
    return f"by up to {gap:.2g} relative"


def un_gap_text(simulated: float, published: float) -> str:
    """The 'un' claim's note (it depends on the simulation, the criterion does not): how far
    the simulated 'un' laws are from their base laws (:func:`differ_by`), beside the
    published gap."""
    pub = f"(published: up to {published:.2g})"
    return f"simulated: the un laws differ from their base laws {differ_by(simulated)} {pub}"


def unknown_input_claim(bound: float) -> Callable[[Path], dict]:
    """Mean improvement of MRAC un over new MRAC and DFMRAC un over DFMRAC, in %; its note:
    how far apart the simulated laws are (:func:`un_gap`)."""

    def stat(tables: list[pd.DataFrame]) -> float:
        vals = [(1 - t[un] / t[base]).to_numpy() for t in tables for un, base in UN_PAIRS]
        return float(100.0 * np.concatenate(vals).mean())

    def compute(root: Path | SimulatedCells) -> dict:
        pubs = [_pub_table(t, m) for _, t, m, _ in UN_EXPERIMENTS]
        sims = [_simulated(root, e, t, m, k) for e, t, m, k in UN_EXPERIMENTS]
        pub, sim = stat(pubs), stat(sims)
        out = bound_verdict("mean improvement of the 'un' extensions", sim, pub, bound)
        out["note"] = un_gap_text(un_gap(sims), un_gap(pubs))
        return {"published": round(pub, 1), "simulated": round(sim, 1), **out}

    compute.tables = tuple(t for _, t, _, _ in UN_EXPERIMENTS)
    return compute


def drift_claim(root: Path) -> dict:
    """Growth of max |W_1|, |W_2| from the first to the last 10 % of the weight-drift run."""
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    exp = root / "weight_drift"
    runs = pd.read_csv(exp / "runs.csv")
    growth = {}
    for _, r in runs.iterrows():
        path = exp / "traces" / f"{r['run_key']}.npz"
        if not path.exists():
            raise FileNotFoundError(f"{path}: weight_drift needs its traces")
        w = np.abs(load_npz(path, {"W"})["W"][:, :2])
        n = w.shape[0]
        growth[r["preset"]] = float(w[-n // 10 :].max() / w[: n // 10].max())
    mrac, df = growth.get("new_mrac", np.nan), growth.get("dfmrac", np.nan)
    return {
        "published": "MRAC W1, W2 grow indefinitely; DFMRAC bounded (Figures 11-13, 17-19)",
        "simulated": f"growth new MRAC {mrac:.2f}x, old MRAC {growth.get('old_mrac', np.nan):.2f}x, "
        f"DFMRAC {df:.2f}x",
        "criterion": "new MRAC growth > 3x and DFMRAC growth < 2x (last vs first 10 % of 300 s)",
        "holds": bool(mrac > 3 and df < 2),
    }


def reduced_claim(bound: float) -> Callable[[Path], dict]:
    def compute(root: Path) -> dict:
        diffs = []
        for exp in ("reduced_sine_5mm", "reduced_step_5mm_s"):
            for metric in ("max_error_nm", "rmse_nm"):
                t = _sim_table(root, exp, metric, None).iloc[0]
                diffs.append(abs(t["new_mrac_reduced"] / t["new_mrac"] - 1))
                diffs.append(abs(t["dfmrac_reduced"] / t["dfmrac"] - 1))
        worst = 100.0 * max(diffs)
        out = {
            "published": "performance not affected (Figures 42, 57)",
            "simulated": round(worst, 2),
            "criterion": f"largest relative difference reduced vs full <= {bound:.0f} %, "
            "simulated (published: Figures 42, 57 say so, with no number to check)",
            "holds": bool(worst <= bound),
        }
        if max(diffs) <= INDISTINGUISHABLE:  # the simulation cannot tell them apart
            out["note"] = (
                f"simulated: the reduced presets differ from the full ones {differ_by(max(diffs))}"
            )
        return out

    return compute


def snr_dob_claim(root: Path) -> dict:
    import pandas as pd  # late: what is reused from a stamp needs no pandas

    exp = root / "snr_dob_fig60"
    runs = pd.read_csv(exp / "runs.csv")
    runs = runs[runs["status"] == "ok"].set_index("dob.kind")
    red_max = 100 * (1 - runs.loc["snr", "max_error_nm"] / runs.loc["classical", "max_error_nm"])
    red_rmse = 100 * (1 - runs.loc["snr", "rmse_nm"] / runs.loc["classical", "rmse_nm"])
    return {
        "published": "max -32.4 %, RMSE -20.5 % (40.24 -> 27.22 nm, 7.33 -> 5.83 nm)",
        "simulated": f"max {-red_max:+.1f} %, RMSE {-red_rmse:+.1f} %",
        "criterion": "SNR-DOB lowers both max error and RMSE",
        "holds": bool(red_max > 0 and red_rmse > 0),
    }


def _above(x):
    return lambda v: v >= x - 1e-15


def _up_to(x):
    return lambda v: v <= x + 1e-15


def _all(v):
    return np.ones(len(v), dtype=bool)


#: The experiment of Tables 8/9.
F89 = "table08_09_sine_frequency_1mm"

CLAIMS: tuple[Claim, ...] = (
    Claim(
        "Sine >= 100 um at 0.2 Hz: new adaptive controllers ~70 % less max error than PI-SFC/old MRAC",
        "5.1.1, Table 4",
        reduction_claim(
            "sine_sweep", 4, "max_error_nm", "reference.amplitude_m", _above(1e-4), NEW, OLD, 70
        ),
        ("sine_sweep",),
    ),
    Claim(
        "Sine >= 100 um at 0.2 Hz: new adaptive controllers ~85 % less RMSE than PI-SFC/old MRAC",
        "5.1.1, Table 5",
        reduction_claim(
            "sine_sweep", 5, "rmse_nm", "reference.amplitude_m", _above(1e-4), NEW, OLD, 85
        ),
        ("sine_sweep",),
    ),
    Claim(
        "Sine amplitudes up to 1 um: no significant difference between controllers (max error)",
        "5.1.1, Table 4",
        spread_claim("sine_sweep", 4, "max_error_nm", "reference.amplitude_m", _up_to(1e-6), 60),
        ("sine_sweep",),
    ),
    Claim(
        "Sine 1 mm, 0.25-2 Hz: ~95 % less max error than PI-SFC/old MRAC",
        "5.1.2, Table 8",
        reduction_claim(F89, 8, "max_error_nm", "reference.frequency_hz", _all, NEW, OLD, 95),
        ("table08_09_sine_frequency_1mm",),
    ),
    Claim(
        "Sine 1 mm, 0.25-2 Hz: ~95 % less RMSE than PI-SFC/old MRAC",
        "5.1.2, Table 9",
        reduction_claim(F89, 9, "rmse_nm", "reference.frequency_hz", _all, NEW, OLD, 95),
        ("table08_09_sine_frequency_1mm",),
    ),
    Claim(
        "Sine 1 mm: DFMRAC ~30 % less max error than new MRAC",
        "5.1.2, Table 8",
        reduction_claim(
            F89, 8, "max_error_nm", "reference.frequency_hz", _all, ("dfmrac",), ("new_mrac",), 30
        ),
        ("table08_09_sine_frequency_1mm",),
    ),
    Claim(
        "Sine 1 mm: DFMRAC ~60 % less RMSE than new MRAC",
        "5.1.2, Table 9",
        reduction_claim(
            F89, 9, "rmse_nm", "reference.frequency_hz", _all, ("dfmrac",), ("new_mrac",), 60
        ),
        ("table08_09_sine_frequency_1mm",),
    ),
    Claim(
        "10 mm step at 1-5 mm/s: ~60 % less max error than PI-SFC/old MRAC",
        "5.2.2, Table 18",
        reduction_claim(
            "table18_19_velocity_sweep",
            18,
            "max_error_nm",
            "reference.v_max_m_s",
            _all,
            NEW,
            OLD,
            60,
        ),
        ("table18_19_velocity_sweep",),
    ),
    Claim(
        "10 mm step at 1-5 mm/s: ~75 % less RMSE than PI-SFC/old MRAC",
        "5.2.2, Table 19",
        reduction_claim(
            "table18_19_velocity_sweep", 19, "rmse_nm", "reference.v_max_m_s", _all, NEW, OLD, 75
        ),
        ("table18_19_velocity_sweep",),
    ),
    Claim(
        "The unknown-input-matrix extensions bring no significant improvement",
        "Abstract, Ch. 6; Tables 4-9, 18-19",
        unknown_input_claim(15),
        tuple(dict.fromkeys(e for e, *_ in UN_EXPERIMENTS)),
    ),
    Claim(
        "MRAC's weights drift while DFMRAC's stay bounded",
        "3.1, 4.1-4.2, 5.1",
        drift_claim,
        ("weight_drift",),
        "the weight traces of a 300 s run (Figures 11-13, 17-19); no table holds them",
    ),
    Claim(
        "The reduced adaptive controllers perform the same",
        "5.1.1, 5.2.2 (Fig. 42, 57)",
        reduced_claim(10),
        ("reduced_sine_5mm", "reduced_step_5mm_s"),
        "simulated reduced against full presets (Figures 42, 57); no table has a reduced column",
    ),
    Claim(
        "The SNR-DOB lowers max error and RMSE against the classical DOB",
        "Ch. 6 (Fig. 60)",
        snr_dob_claim,
        ("snr_dob_fig60",),
        "Fig. 60 is a Chapter 4 simulation, in no machine table and so in no fold",
    ),
)
