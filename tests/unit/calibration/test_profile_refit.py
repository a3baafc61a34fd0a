"""``identifiability.profile_refit``: the profile re-fits the other parameters at each point.

On the cheap synthetic target (conftest): two free parameters, the noise level that made
the target and the static friction, which a 100 nm sine with noise barely sees. The
re-fitted profile can only be at or below the slice (the trust-region steps only lower the
cost), and its minimum along the noise level sits at the grid point nearest the true sigma.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from calibration_helpers import TRUE_SIGMA, calibration_yaml

from npmdm_cli.calibration import session

PARAMS = (
    "\n  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log, initial: 1.5e-9}"
    "\n  plant.friction.static_N: {bounds: [1.0, 10.0], scale: log, initial: 5.0}"
)


@pytest.mark.parametrize("refit", [False, True])
def test_refitted_profile_is_below_the_slice(workdir, synthetic_published, refit):
    ident = "{jacobian: false, profile_points: 5, profile_refit: %s, profile_budget: 8}" % (
        "true" if refit else "false"
    )
    (workdir / "tiny.yaml").write_text(
        calibration_yaml(
            parameters=PARAMS,
            identifiability=ident,
            optimiser="{method: least_squares, starts: 1, max_evaluations: 12, fd_step: 0.01,"
            " tolerance: 1.0e-6}",
        )
    )
    session.calibrate(
        workdir / "tiny.yaml", results_root=workdir / "results", holdout=False,
        published=synthetic_published, echo=lambda s: None,
    )  # fmt: skip
    doc = json.loads((workdir / "results" / "tiny" / "calibration.json").read_text())
    prof = doc["identifiability"]["profiles"]
    cols = doc["identifiability"]["profile_columns"]
    assert set(prof) == {"sensor.noise_std_m", "plant.friction.static_N"}
    if not refit:
        assert len(cols) == 2 and all(len(p) == 2 for pts in prof.values() for p in pts)
        return
    assert cols[-1] == "objective (others re-fitted)"
    for pts in prof.values():
        a = np.array(pts)
        assert a.shape == (5, 3)
        assert np.all(a[:, 2] <= a[:, 1] * (1 + 1e-12))  # a profile never exceeds its slice
    noise = np.array(prof["sensor.noise_std_m"])
    nearest = np.argmin(np.abs(np.log(noise[:, 0] / TRUE_SIGMA)))
    assert np.argmin(noise[:, 2]) == nearest
    # along the friction level the noise is re-fitted: far from its optimum the slice of a
    # badly placed noise level is worse than the profile
    fric = np.array(prof["plant.friction.static_N"])
    assert fric[:, 2].max() <= fric[:, 1].max()
