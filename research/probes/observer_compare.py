"""The table of configs/of_dfmrac_compare.yaml: tracking, velocity-estimate noise, control RMS.

Usage: ``python research/probes/observer_compare.py RESULTS_DIR`` after
``npmdm run configs/of_dfmrac_compare.yaml --save-traces``. Reads ``runs.csv`` (RMSE and
maximum of the measured error ``r - y``, Eq. 35-36, over the config's window) and each run's
traces (kept every 10th sample; the RMS of white-noise-dominated signals is unchanged by the
subsampling) for, over the same window:

* ``v noise``: RMS(v_hat - x2), the velocity estimate against the true velocity (Eq. 4's
  differentiator, or the observer's ``x^_2``);
* ``true RMSE`` / ``true max``: of ``r - x1`` with the true position;
* ``u RMS``: the control signal (after the DOB and the saturation), and ``u noise``:
  ``RMS(diff u) / sqrt(2)`` on the kept samples, the white part of ``u`` (a 1 Hz sine
  moves ``u`` by less than 1e-3 of its amplitude between kept samples).

Prints a markdown table.
"""

from __future__ import annotations

import ast
import csv
import sys
from pathlib import Path

import numpy as np


def rows(results: Path) -> list[dict[str, str]]:
    return list(csv.DictReader((results / "runs.csv").open()))


def window(row: dict[str, str]) -> tuple[float, float]:
    """The run's metric window (the swept ``metrics.window_s`` column)."""
    t0, t1 = ast.literal_eval(row.get("metrics.window_s") or "[0.0, None]")
    return float(t0), (np.inf if t1 is None else float(t1))


def main(results: Path) -> None:
    print(
        "| setting | controller | RMSE r-y [nm] | max r-y [nm] | true RMSE r-x1 [nm] "
        "| true max [nm] | v noise RMS [m/s] | u RMS [V] | u noise [V] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows(results):
        tr = np.load(results / "traces" / f"{r['run_key']}.npz")
        t = tr["t"]
        t0, t1 = window(r)
        m = (t >= t0) & (t <= t1)
        setting = f"{float(r['reference.amplitude_m']):g} m, dob {r['dob.kind']}"
        e_true = (tr["r"] - tr["x1"])[m]
        vn = (tr["v_hat"] - tr["x2"])[m]
        print(
            f"| {setting} | {r['controller']} | {float(r['rmse_nm']):.3f} | "
            f"{float(r['max_error_nm']):.3f} | {np.sqrt(np.mean(e_true**2)) * 1e9:.3f} | "
            f"{np.abs(e_true).max() * 1e9:.3f} | {np.sqrt(np.mean(vn**2)):.3g} | "
            f"{np.sqrt(np.mean(tr['u'][m] ** 2)):.4g} | "
            f"{np.sqrt(np.mean(np.diff(tr['u'][m]) ** 2) / 2):.3g} |"
        )


if __name__ == "__main__":
    main(Path(sys.argv[1]))
