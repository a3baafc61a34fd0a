"""Margins of the nominal loop against a hand-computed first-order loop, and the check of P."""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.tuning.margins import loop_margins


def test_first_order_loop_phase_margin_and_delay():
    # L(s) = 2 / (s + 1): |L| = 1 at w = sqrt(3), arg L = -60 deg -> PM 120 deg, no GM
    a, b, k = np.array([[-1.0]]), np.array([1.0]), np.array([2.0])
    m = loop_margins(a, b, k)
    assert m.gain_crossover_rad_s == pytest.approx(math.sqrt(3.0), rel=1e-9)
    assert m.phase_deg == pytest.approx(120.0, abs=1e-6)
    assert math.isinf(m.gain_db)
    # a delay T takes w T of phase at the same crossover
    t = 0.5
    md = loop_margins(a, b, k, delay_s=t)
    assert md.phase_deg == pytest.approx(120.0 - math.degrees(math.sqrt(3.0) * t), abs=1e-6)
    # and makes a phase crossover: -atan(w) - w T = -pi; the margin is -20 log10 |L| there
    w = md.phase_crossover_rad_s
    assert -math.atan(w) - w * t == pytest.approx(-math.pi, abs=1e-8)
    assert md.gain_db == pytest.approx(-20 * math.log10(2 / math.hypot(w, 1.0)), abs=1e-6)
