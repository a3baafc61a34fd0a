"""The dead-zone law (control/laws/dead_zone.py): frozen inside the zone, the integral law
outside it, and bounded weights where the integral law drifts."""

from __future__ import annotations

import math

import numpy as np

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study import simulation as S

TS = 1e-4
# Table-12 gains with Gamma_2 raised to 1e8 so that the drifting W2 is large (as in
# test_adaptive.test_sigma_and_projection_bound_the_drift)
DRIFT_GAINS = [10.0, 1e8, 1e6, 1e2, 1e2]


def _run(controller: dict, duration_s: float, every: int = 1, force_N: float = 0.0):
    cfg = ExperimentConfig(
        duration_s=duration_s,
        sensor={"noise_std_m": 1e-9},
        plant={"external_force_N": force_N},
        controllers=[controller],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 5 / (2 * math.pi)},
    )
    inputs = S.prepare(cfg, cfg.controllers[0], 0)
    out = S.run(inputs, trace_every=every)
    assert out.status == 0, out.reason
    return inputs, out


def test_weights_freeze_inside_the_zone_and_follow_the_integral_law_outside():
    """Per sample: W[k+1] == W[k] where |s[k]| <= e0, else W[k] + Ts Gamma phi[k] s[k]."""
    e0 = 1.0e-8  # below std(s) = 1.25e-8: both cases occur often
    inputs, out = _run({"preset": "deadzone_mrac", "e0": e0, "gains": DRIFT_GAINS}, 0.2)
    w, phi, s = out.traces["W"], out.traces["phi"], out.traces["s"]
    inside = np.abs(s[:-1]) <= e0
    assert 0.2 < inside.mean() < 0.8
    np.testing.assert_array_equal(w[1:][inside], w[:-1][inside])
    step = TS * inputs.kernel.law.gain * phi[:-1] * s[:-1, None]
    np.testing.assert_array_equal(w[1:][~inside], (w[:-1] + step)[~inside])


def test_a_zero_width_zone_is_the_integral_law_bit_for_bit():
    _, dz = _run({"preset": "deadzone_mrac", "e0": 1e-300}, 0.2)
    _, mrac = _run({"preset": "new_mrac"}, 0.2)
    for name in ("W", "u", "e", "s"):
        np.testing.assert_array_equal(dz.traces[name], mrac.traces[name])


def test_dead_zone_bounds_the_drift_of_the_integral_law():
    """30 s, 1 nm noise, a constant 0.05 N force to learn. Measured (seed 0): the integral
    law's W2 drifts 1.06e-5 (3 s) -> 4.06e-5 (15 s) -> 7.80e-5 (30 s) while W3 learns the
    force (1.27e-3); the dead zone (e0 = 8e-8) learns W3 = 1.48e-3 in the first seconds and
    then holds every weight still (W at 3 s == W at 30 s), W2 = 3.0e-6; RMSE 3.10 nm against
    3.05 nm (integral) and 3.86 nm (no adaptation)."""
    runs = {
        law: _run({"preset": "new_mrac", "law": law, "gains": DRIFT_GAINS}, 30.0, 100, 0.05)[1]
        for law in ("integral", "dead_zone", "none")
    }
    w_int, w_dz = runs["integral"].traces["W"], runs["dead_zone"].traces["W"]
    n = w_int.shape[0]
    assert abs(w_int[-1, 1]) > 5 * abs(w_int[n // 10, 1])  # the integral law drifts
    np.testing.assert_array_equal(w_dz[n // 10], w_dz[-1])  # the dead zone holds still
    assert abs(w_dz[-1, 1]) < abs(w_int[-1, 1]) / 10
    assert abs(w_dz[-1, 2]) > 0.5 * abs(w_int[-1, 2])  # and it has learnt the force
    rmse = {k: float(np.sqrt(np.mean(o.e**2))) for k, o in runs.items()}
    assert rmse["dead_zone"] < 0.9 * rmse["none"]
