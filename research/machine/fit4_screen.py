"""Screen a candidate mechanism on top of a model overlay: train and hold-out cells, one pass.

Usage (from the repository root):
  PYTHONPATH=. python research/machine/fit4_screen.py OUT.json BASE_OVERLAY [KEY=VALUE ...]
The KEY=VALUE pairs go into the calibration's `fixed` on top of the overlay (the cells and
pinned seeds of the calibration config the overlay names, e.g.
configs/calibration/npmdm_fit3.yaml); nothing is fitted. Prints the
training objective, the per-group medians and the per-table/controller signed medians.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from npmdm_cli.calibration.config import load_calibration
from npmdm_cli.calibration.objective import Evaluator
from npmdm_cli.calibration.output import read_overlay, summary

CAL = Path("configs/calibration/npmdm_fit3.yaml")
NEW = ("new_mrac", "mrac_un", "dfmrac", "dfmrac_un")


def _value(text: str) -> object:
    """A number if it parses as one (YAML 1.1 reads 1e-4 as a string), else YAML."""
    try:
        return float(text) if any(c in text for c in ".eE") else int(text)
    except ValueError:
        return yaml.safe_load(text)


def groups(cells: pd.DataFrame) -> dict[str, float]:
    """Median |log10 ratio| of the issue-9 groups."""
    a = np.abs(np.log10(cells["ratio"].astype(float)))
    tr = cells["split"] == "train"
    ho = cells["split"] == "holdout"
    t49 = cells["table"].astype(str).isin([str(t) for t in range(4, 10)])
    return {
        "train_median": float(a[tr].median()),
        "train_worst": float(a[tr].max()),
        "holdout_adaptive_4_9": float(a[ho & t49].median()),
        "holdout_adaptive_4_7": float(
            a[ho & cells["table"].astype(str).isin(["4", "5", "6", "7"])].median()
        ),
        "holdout_adaptive_8_9": float(a[ho & cells["table"].astype(str).isin(["8", "9"])].median()),
        "holdout_14_19": float(a[ho & ~t49].median()),
    }


def main() -> None:
    out, base, *pairs = sys.argv[1:]
    ov = read_overlay(Path(base))
    # the overlay's own calibration config (its parameters, cells and pinned seeds)
    cal = Path(ov.calibration.split()[0]) if ov.calibration else CAL
    cfg, _ = load_calibration(cal)
    extra = {k: _value(v) for k, v in (p.split("=", 1) for p in pairs)}
    values = {k: ov.set[k] for k in cfg.parameters}
    fixed = {**cfg.fixed, **{k: v for k, v in ov.set.items() if k not in cfg.parameters}, **extra}
    c = cfg.model_copy(update={"fixed": fixed})
    t0 = time.time()
    ev = Evaluator(c, cal, Path(f"results/screen-{Path(out).stem}"), jobs=2)
    e, _ = ev.evaluate(values, count=False)
    hold, failed = ev.simulate(ev.holdout_plans(), values)
    cells = pd.concat([e.cells, hold], ignore_index=True)
    g = groups(cells)
    lr = np.log10(cells["ratio"].astype(float))
    cells = cells.assign(lr=lr, kind=np.where(cells["controller"].isin(NEW), "new", "base"))
    signed = cells.groupby(["table", "kind"])["lr"].median().unstack().round(2)
    print(Path(out).stem, extra, f"objective {e.objective:.5f}", f"failed {failed}")
    print({k: round(v, 3) for k, v in g.items()}, f"{time.time() - t0:.0f} s")
    print(signed.T.to_string())
    s = summary(cells.drop(columns=["lr", "kind"]), ev.protocol.train_tables)
    Path(out).write_text(
        json.dumps(
            {
                "base": base,
                "extra": extra,
                "objective": e.objective,
                "groups": g,
                "summary": s,
                "cells": cells.to_dict(orient="records"),
            },
            indent=1,
            default=str,
        )
    )


if __name__ == "__main__":
    main()
