"""Profile of the training objective along the LuGre bristle stiffness sigma0 (npmdm_fit5).

Usage (from the repository root):
  PYTHONPATH=. python research/machine/sigma0_profile.py OUT.json [SIGMA0 ...]

At each sigma0 (N/m) the other six free parameters of configs/calibration/npmdm_fit5.yaml
are re-fitted to the 108 training cells (least_squares, tolerance 1e-3, the config's cells,
seeds and bounds) from two starts, fit5's optimum and the local optimum of its first start
alone (research/machine/fit5_single/), and the better training objective is kept: a
profile, not a slice. Only then are the hold-out cells simulated at that point, for the
record; they choose nothing. Prints one line per sigma0 and writes OUT.json.
  PYTHONPATH=. python research/machine/sigma0_profile.py --plot OUT.json FIGURE.png
draws the profile (training objective; hold-out medians beside it) from OUT.json.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from npmdm_cli.calibration.config import load_calibration
from npmdm_cli.calibration.objective import Evaluator, to_unit

CAL = Path("configs/calibration/npmdm_fit5.yaml")
SINGLE = Path("research/machine/fit5_single/npmdm_fit5_single_start.calibration.json")
FIT = Path("research/calibrations/npmdm_fit5.calibration.json")
S0 = "plant.lugre.sigma0_N_per_m"
GRID = (1.0e5, 2.0e5, 5.0e5, 1.0e6, 2.0e6, 2.83e6, 5.0e6, 1.0e7)


def groups(cells) -> dict[str, float]:
    a = np.abs(np.log10(cells["ratio"].astype(float)))
    tab = cells["table"].astype(int)
    ho = cells["split"] == "holdout"
    return {
        "holdout_adaptive_4_9": float(a[ho & (tab <= 9)].median()),
        "holdout_adaptive_4_7": float(a[ho & (tab <= 7)].median()),
        "holdout_adaptive_8_9": float(a[ho & tab.isin([8, 9])].median()),
        "holdout_14_19": float(a[ho & (tab >= 14)].median()),
    }


def plot(rows: list[dict], path: Path) -> None:
    """Training objective and hold-out medians against sigma0 (log axes), two panels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s0 = [r["sigma0"] for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    a.plot(s0, [r["objective"] for r in rows], "o-", color="C0")
    a.set(xscale="log", yscale="log", xlabel="LuGre sigma0 (N/m)",
          ylabel="training objective (the other six re-fitted)")  # fmt: skip
    a.set_title("what the 108 training cells say", fontsize="medium")
    for key, lab, c in (("holdout_adaptive_4_9", "adaptive columns, Tables 4-9", "C1"),
                        ("holdout_14_19", "Tables 14-19", "C2"),
                        ("train_median", "training cells", "C0")):  # fmt: skip
        b.plot(s0, [r[key] for r in rows], "o-", color=c, label=lab)
    b.axhline(0.176, color="C1", ls=":", lw=1, label="adaptive target 0.176")
    b.set(xscale="log", xlabel="LuGre sigma0 (N/m)", ylabel="median |log10(sim / published)|")
    b.set_title("what they predict (hold-out: recorded, never fitted)", fontsize="medium")
    b.legend(fontsize="small", loc="center left")  # the empty band between the curves
    for ax in (a, b):
        ax.grid(True, which="major", alpha=0.3)
    fig.suptitle("npmdm_fit5: profile along sigma0")
    fig.savefig(path, dpi=110)


def main() -> None:
    if sys.argv[1] == "--plot":
        plot(json.loads(Path(sys.argv[2]).read_text()), Path(sys.argv[3]))
        return
    out = Path(sys.argv[1])
    grid = [float(x) for x in sys.argv[2:]] or list(GRID)
    cfg, _ = load_calibration(CAL)
    starts = [json.loads(p.read_text())["parameters"] for p in (FIT, SINGLE)]
    rows = []
    for s0 in grid:
        params = {k: p for k, p in cfg.parameters.items() if k != S0}
        c = cfg.model_copy(update={"parameters": params, "fixed": {**cfg.fixed, S0: s0}})
        ev = Evaluator(c, CAL, Path("results/sigma0-profile"), jobs=2)
        t0 = time.time()
        for start in starts:
            z0 = to_unit(c, {k: start[k] for k in params})
            least_squares(
                ev.residuals, z0, bounds=(0.0, 1.0), method="trf", diff_step=c.optimiser.fd_step,
                ftol=c.optimiser.tolerance, xtol=c.optimiser.tolerance, gtol=c.optimiser.tolerance,
            )  # fmt: skip
        best = ev.best
        hold, _ = ev.simulate(ev.holdout_plans(), best.values)
        cells = pd.concat([best.cells, hold], ignore_index=True)
        a = np.abs(np.log10(best.cells["ratio"].astype(float)))
        row = {
            "sigma0": s0,
            "objective": best.objective,
            "train_median": float(a.median()),
            "train_worst": float(a.max()),
            "evaluations": ev.n_evals,
            "wall_s": round(time.time() - t0, 1),
            "parameters": best.values,
            **groups(cells),
        }
        rows.append(row)
        print(
            f"sigma0 {s0:9.3g}  objective {row['objective']:.5f}  train {row['train_median']:.3f}"
            f" / {row['train_worst']:.3f}  hold-out adaptive {row['holdout_adaptive_4_9']:.3f}"
            f"  14-19 {row['holdout_14_19']:.3f}  F_s {best.values['plant.friction.static_N']:.3g}"
            f"  ({ev.n_evals} evaluations, {row['wall_s']:.0f} s)",
            flush=True,
        )
        out.write_text(json.dumps(rows, indent=1, default=float))


if __name__ == "__main__":
    main()
