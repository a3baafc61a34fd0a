"""Every claim's published figure recomputed by hand from ``published.csv``.

The claims code (:mod:`npmdm_cli.published.claims`) computes each statistic with pandas pivots;
here the same statistic is written out from the claim's text with the csv module and plain
arithmetic. The results root handed to the claims holds the published cells as if they were
the simulated runs, so the simulated figure must come out equal to the published one too.
"""

from __future__ import annotations

import csv
import re
from collections import defaultdict
from pathlib import Path

import pytest

from npmdm_cli.published import claims as C

DATA = Path(C.__file__).resolve().parent / "data" / "published.csv"
NEW = ["new_mrac", "mrac_un", "dfmrac", "dfmrac_un"]
OLD = ["pi_sfc", "old_mrac_machine"]


def _cells() -> dict[tuple[int, str], dict[float, dict[str, float]]]:
    """(table, metric) -> row value -> controller -> published value."""
    out: dict = defaultdict(lambda: defaultdict(dict))
    with DATA.open(newline="") as f:
        for row in csv.DictReader(f):
            if row["row_key"]:
                key = (int(row["table"]), row["metric"])
                out[key][float(row["row_value"])][row["controller"]] = float(row["value"])
    return out


CELLS = _cells()


def reduction(table, metric, keep, new, ref) -> float:
    """Mean over the kept rows and the ``new`` controllers of 1 - new / mean(ref), in %."""
    terms = []
    for value, row in CELLS[(table, metric)].items():
        if keep(value):
            ref_mean = sum(row[c] for c in ref) / len(ref)
            terms += [1.0 - row[c] / ref_mean for c in new]
    return 100.0 * sum(terms) / len(terms)


def spread(table, metric, keep) -> float:
    """Largest (max - min) / mean over the six controllers, over the kept rows, in %."""
    worst = 0.0
    for value, row in CELLS[(table, metric)].items():
        if keep(value):
            v = [row[c] for c in OLD + NEW]
            worst = max(worst, (max(v) - min(v)) / (sum(v) / len(v)))
    return 100.0 * worst


def unknown_input() -> float:
    """Mean of 1 - mrac_un / new_mrac and 1 - dfmrac_un / dfmrac over Tables 4-9, 18, 19."""
    terms = []
    for table, metric in [(4, "max_error_nm"), (5, "rmse_nm"), (6, "max_error_nm"),
                          (7, "rmse_nm"), (8, "max_error_nm"), (9, "rmse_nm"),
                          (18, "max_error_nm"), (19, "rmse_nm")]:  # fmt: skip
        for row in CELLS[(table, metric)].values():
            terms.append(1.0 - row["mrac_un"] / row["new_mrac"])
            terms.append(1.0 - row["dfmrac_un"] / row["dfmrac"])
    return 100.0 * sum(terms) / len(terms)


def every(_):
    return True


# claim source -> the figure by hand, in the order of C.CLAIMS; the rows and controllers are
# the ones the claim's text names
BY_HAND = {
    0: reduction(4, "max_error_nm", lambda a: a >= 1e-4, NEW, OLD),  # >= 100 um
    1: reduction(5, "rmse_nm", lambda a: a >= 1e-4, NEW, OLD),
    2: spread(4, "max_error_nm", lambda a: a <= 1e-6),  # up to 1 um
    3: reduction(8, "max_error_nm", every, NEW, OLD),
    4: reduction(9, "rmse_nm", every, NEW, OLD),
    5: reduction(8, "max_error_nm", every, ["dfmrac"], ["new_mrac"]),
    6: reduction(9, "rmse_nm", every, ["dfmrac"], ["new_mrac"]),
    7: reduction(18, "max_error_nm", every, NEW, OLD),
    8: reduction(19, "rmse_nm", every, NEW, OLD),
    9: unknown_input(),
}

ROW_KEY = {4: "reference.amplitude_m", 5: "reference.amplitude_m",
           6: "reference.frequency_hz", 7: "reference.frequency_hz",
           8: "reference.frequency_hz", 9: "reference.frequency_hz",
           18: "reference.v_max_m_s", 19: "reference.v_max_m_s"}  # fmt: skip
EXPERIMENT = {4: "sine_sweep", 5: "sine_sweep", 6: "table06_07_sine_frequency_100nm",
              7: "table06_07_sine_frequency_100nm", 8: "table08_09_sine_frequency_1mm",
              9: "table08_09_sine_frequency_1mm", 18: "table18_19_velocity_sweep",
              19: "table18_19_velocity_sweep"}  # fmt: skip


@pytest.fixture(scope="module")
def published_as_runs(tmp_path_factory) -> Path:
    """A results root whose runs.csv hold the published cells (one run per row and preset)."""
    root = tmp_path_factory.mktemp("published_runs")
    runs: dict = defaultdict(lambda: defaultdict(dict))  # experiment -> (row, preset) -> cells
    for (table, metric), rows in CELLS.items():
        if table not in EXPERIMENT:
            continue
        for value, row in rows.items():
            for preset, cell in row.items():
                runs[EXPERIMENT[table]][(table, value, preset)][metric] = cell
    for experiment, cells in runs.items():
        (root / experiment).mkdir()
        with (root / experiment / "runs.csv").open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["status", "preset", "row_key", *sorted(ROW_KEY.values()),
                        "max_error_nm", "rmse_nm"])  # fmt: skip
            merged: dict = defaultdict(dict)
            for (table, value, preset), m in cells.items():
                merged[(ROW_KEY[table], value, preset)].update(m)
            for (key, value, preset), m in merged.items():
                keys = [value if k == key else "" for k in sorted(ROW_KEY.values())]
                w.writerow(["ok", preset, key, *keys,
                            m.get("max_error_nm", ""), m.get("rmse_nm", "")])  # fmt: skip
    return root


def test_by_hand_figures_are_the_thesis_numbers():
    """Anchors for the by-hand arithmetic itself: Table 8 has eight frequencies, and new
    controllers do reduce the 1 mm errors by most of the claimed ~95 %."""
    assert len(CELLS[(8, "max_error_nm")]) == 8
    assert 80 < BY_HAND[3] < 100 and 80 < BY_HAND[4] < 100


@pytest.mark.parametrize("index", sorted(BY_HAND))
def test_claim_published_and_simulated_figures_are_the_by_hand_ones(index, published_as_runs):
    claim = C.CLAIMS[index]
    got = claim.compute(published_as_runs)
    want = BY_HAND[index]
    assert got["published"] == pytest.approx(want, abs=0.051), claim.text
    assert got["simulated"] == pytest.approx(want, abs=0.051), claim.text


def test_claimed_percentages_are_in_the_criteria(published_as_runs):
    """Each reduction claim's criterion names the published reduction it is judged against
    (two-sided) and the percentage its text quotes."""
    for index in (0, 1, 3, 4, 5, 6, 7, 8):
        claim = C.CLAIMS[index]
        quoted = re.search(r"~(\d+) %", claim.text).group(1)
        out = claim.compute(published_as_runs)
        assert f"text claims ~{quoted} %" in out["criterion"]
        assert f"within +-20 points of the published {out['published']:.1f} %" in out["criterion"]


def test_snr_dob_published_percentages_follow_from_its_nanometres():
    """Fig. 60: 40.24 -> 27.22 nm max error and 7.33 -> 5.83 nm RMSE are -32.4 % and -20.5 %."""
    text = C.snr_dob_claim.__code__.co_consts
    published = next(c for c in text if isinstance(c, str) and c.startswith("max -"))
    nums = [float(x) for x in re.findall(r"\d+\.\d+", published)]
    red_max, red_rmse, max0, max1, rmse0, rmse1 = nums
    assert red_max == pytest.approx(100 * (1 - max1 / max0), abs=0.05)
    assert red_rmse == pytest.approx(100 * (1 - rmse1 / rmse0), abs=0.05)
