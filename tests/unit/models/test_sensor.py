"""Tests of npmdm_cli.models.sensor: first-order Gauss-Markov noise and periodic error.

References: the AR(1) recurrence written as a Python loop; its stationary variance sigma^2
and autocorrelation a^L (Brown & Hwang); the sinusoid's period and amplitude.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.models.sensor import ar1_coefficient, gauss_markov_noise, periodic_error

TS = 1e-4


def test_zero_correlation_time_is_the_white_noise():
    """tau_c = 0 gives sigma w_k, bit for bit the white noise drawn from the same w."""
    w = np.random.default_rng(0).standard_normal(1000)
    assert np.array_equal(gauss_markov_noise(w, 1e-9, TS, 0.0), w * 1e-9)


def test_recurrence():
    """n_0 = sigma w_0, n_k = a n_(k-1) + sqrt(1 - a^2) sigma w_k (rtol 1e-12)."""
    w = np.random.default_rng(1).standard_normal(500)
    sigma, tau = 2e-9, 3e-3
    a = math.exp(-TS / tau)
    want = np.empty_like(w)
    want[0] = sigma * w[0]
    for k in range(1, w.size):
        want[k] = a * want[k - 1] + math.sqrt(1 - a * a) * sigma * w[k]
    np.testing.assert_allclose(gauss_markov_noise(w, sigma, TS, tau), want, rtol=1e-12)


def test_stationary_variance_and_correlation():
    """Same sigma as the white noise (within 3 %), lag-L correlation a^L (within 0.02).

    400k samples with tau_c = 10 Ts (about 20k independent blocks).
    """
    w = np.random.default_rng(2).standard_normal(400_000)
    sigma, tau = 1e-9, 10 * TS
    n = gauss_markov_noise(w, sigma, TS, tau)
    assert np.std(n) == pytest.approx(sigma, rel=0.03)
    a = math.exp(-TS / tau)  # the closed form, not the code under test
    for lag in (1, 5, 20):
        corr = np.corrcoef(n[:-lag], n[lag:])[0, 1]
        assert corr == pytest.approx(a**lag, abs=0.02)


def test_ar1_coefficient_is_the_closed_form():
    """a = exp(-Ts / tau_c) (Brown & Hwang), written out for three correlation times."""
    for tau in (1e-3, 3e-3, 10 * TS):
        assert ar1_coefficient(TS, tau) == pytest.approx(math.exp(-TS / tau), rel=1e-15)
    assert ar1_coefficient(TS, 0.0) == 0.0


def test_periodic_error():
    """Period Lambda = 316.5 nm (lambda/2 of He-Ne), amplitude A, phase phi."""
    amp, lam, phase = 1e-9, 316.5e-9, 0.3
    xs = np.linspace(-1e-6, 1e-6, 101)
    for x in xs:
        assert periodic_error(x + lam, amp, lam, phase) == pytest.approx(
            periodic_error(x, amp, lam, phase), abs=1e-20
        )
    vals = np.array([periodic_error(x, amp, lam, phase) for x in np.linspace(0, lam, 1001)])
    assert vals.max() == pytest.approx(amp, rel=1e-5)
    assert periodic_error(0.0, amp, lam, phase) == pytest.approx(amp * math.sin(phase), rel=1e-14)
