"""Alternative (c), no reset between runs: each row re-run with the weights its own first run
ended with (a repeated experiment's warm start), under --model machine; the ratio to the cold
start bounds what carrying the weights over could change."""

import json
import sys
import tempfile

import numpy as np

import npmdm_cli as npmdm

base = "configs/table08_09_sine_frequency_1mm.yaml"

for preset in sys.argv[1:] or ["new_mrac", "dfmrac", "mrac_un", "old_mrac_machine"]:
    cold = npmdm.run(base, {"controllers": [preset]}, model="machine", out=tempfile.mkdtemp())
    out = []
    for _, row in cold.iterrows():
        w = json.loads(row.w_final)
        f = row["reference.frequency_hz"]
        warm = npmdm.run(
            base,
            {
                "controllers": [{"preset": preset, "initial_weights": w}],
                "sweep.product.reference.frequency_hz": [float(f)],
            },
            model="machine",
            out=tempfile.mkdtemp(),
        )
        out.append(
            (f, row.rmse_nm, warm.rmse_nm.iloc[0], row.max_error_nm, warm.max_error_nm.iloc[0])
        )
    a = np.array(out)
    print(
        preset,
        "rmse warm/cold",
        np.round(a[:, 2] / a[:, 1], 6).tolist(),
        "max",
        np.round(a[:, 4] / a[:, 3], 6).tolist(),
        flush=True,
    )
