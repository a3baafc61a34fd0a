"""Every regressor entry ``phi_i`` of ``u_ad = W^T phi`` recomputed from the traced signals.

The table of :mod:`npmdm_cli.control.features` (Eq. 39, 46-47, 77, 135, 184, 187) written out
here in numpy on the kernel's own traces of ``y``, ``v``, ``x_I``, ``u_n``, ``r``, ``r_dot`` and
``r_ddot``, so that a changed term in the kernel's feature code fails. The Stribeck features
use the closed form of Eq. (3): ``exp(-|v/v_s|^delta)`` and the sign as the run's sign mode.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import features as F
from npmdm_cli.models.friction import SIGN_EXACT
from npmdm_cli.study import simulation

NAMES = list(F.FEATURES)


@pytest.fixture(scope="module")
def traced():
    """0.05 s of a 1 um, 5 Hz sine, no DOB (the controller sees ``y`` itself), 1 nm noise,
    every feature in the regressor with gains so small that ``u_ad`` does not act."""
    cfg = ExperimentConfig(
        duration_s=0.05,
        sensor={"noise_std_m": 1e-9},
        dob={"kind": "none"},
        controllers=[{"preset": "old_mrac", "features": NAMES, "gains": [1e-30] * len(NAMES)}],
        reference={"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    )
    inputs = simulation.prepare(cfg, cfg.controllers[0], 0)
    out = simulation.run(inputs, trace_every=1)
    assert out.status == 0
    return inputs, out.traces


def _expected(inputs, tr) -> dict[str, np.ndarray]:
    run = inputs.kernel.run
    vs, delta, katg, mode = (float(run[k]) for k in ("v_s", "delta", "k_atg", "sign"))
    y, v = tr["y"], tr["v_hat"]
    g = np.exp(-(np.abs(v / vs) ** delta))  # Stribeck shape of Eq. (3)
    sgn = np.sign(v) if int(mode) == SIGN_EXACT else 2.0 / math.pi * np.arctan(katg * v)
    return {
        "x1": y,
        "x2": v,
        "one": np.ones_like(y),
        "beta4": (1.0 - g) * sgn,  # Eq. (46)
        "beta5": g * sgn,  # Eq. (47)
        "x1_sq": y * y,  # Eq. (187)
        "x2_sq": v * v,
        "x1_x2": y * v,
        "u_n": tr["u_n"],  # Eq. (77)
        "x_i": tr["x_i"],  # Eq. (135)
        "r": tr["r"],  # Eq. (184)
        "r_dot": tr["r_dot"],
        "r_ddot": tr["r_ddot"],
    }


@pytest.mark.parametrize("name", NAMES)
def test_feature_value_is_its_formula(name, traced):
    inputs, tr = traced
    want = _expected(inputs, tr)[name]
    got = tr["phi"][:, NAMES.index(name)]
    assert np.abs(want).max() > 0, name  # the signal is exercised
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-300)


def test_the_signals_are_not_degenerate(traced):
    """The velocity changes sign, so both signs of the Stribeck features are exercised, and
    the Coulomb part (1 - g) is not rounded to zero."""
    _, tr = traced
    v = tr["v_hat"]
    assert v.min() < 0 < v.max()
    beta4 = tr["phi"][:, NAMES.index("beta4")]
    assert np.abs(beta4).max() > 1e-12
