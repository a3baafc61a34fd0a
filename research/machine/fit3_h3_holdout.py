"""Train and hold-out cells of model overlays (npmdm_fit3, npmdm_fit3_h3) with npmdm_fit3's pinned seeds.

Usage (from the repository root):
  PYTHONPATH=. python research/machine/fit3_h3_holdout.py research/calibrations/npmdm_fit3_h3.holdout.json npmdm_fit3_h3
H3's dp keys go into the calibration's `fixed` (they touch only the new controllers, so the
training objective must come out unchanged: printed as a check).
"""

import json
import sys
from pathlib import Path

import pandas as pd

from npmdm_cli.calibration.config import load_calibration
from npmdm_cli.calibration.models import group_errors
from npmdm_cli.calibration.objective import Evaluator
from npmdm_cli.calibration.output import read_overlay, summary

CAL = Path("configs/calibration/npmdm_fit3.yaml")
cfg, _ = load_calibration(CAL)
out = {}
for model in sys.argv[2:]:
    ov = read_overlay(Path(f"configs/machine/{model}.yaml"))
    values = {k: ov.set[k] for k in cfg.parameters}
    extra = {k: v for k, v in ov.set.items() if k not in cfg.parameters}
    c = cfg.model_copy(update={"fixed": {**cfg.fixed, **extra}})
    ev = Evaluator(c, CAL, Path(f"results/{model}-holdout-scratch"), jobs=2)
    e, _ = ev.evaluate(values, count=False)
    hold, failed = ev.simulate(ev.holdout_plans(), values)
    cells = pd.concat([e.cells, hold], ignore_index=True)
    s = summary(cells, ev.protocol.train_tables)
    g = group_errors(cells[cells["split"] == "holdout"], "ratio")
    print(model, "train objective", e.objective, "holdout failed runs", failed)
    print(g.to_string(index=False))
    for t, d in s["per_table"].items():
        print(
            " table",
            t,
            {sp: round(x.get("median_abs_log10", float("nan")), 3) for sp, x in d.items()},
        )
    out[model] = {
        "objective": e.objective,
        "summary": s,
        "groups": g.to_dict(orient="records"),
        "cells": cells.to_dict(orient="records"),
    }
Path(sys.argv[1]).write_text(json.dumps(out, indent=1, default=str))
