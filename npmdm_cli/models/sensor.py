"""Interferometer errors beyond white noise: coloured noise and periodic error (not in the thesis).

Section 4.2 adds white Gaussian noise of sigma = 1 nm "to the output". Two common
departures of a laser interferometer are modelled:

* **Coloured noise**, a first-order Gauss-Markov (AR(1)) process with correlation time
  ``tau_c`` and the same standard deviation ``sigma``::

      n_0 = sigma w_0,   n_k = a n_(k-1) + sqrt(1 - a^2) sigma w_k,   a = exp(-Ts / tau_c)

  with ``w_k`` the same standard-normal draws, one per sample, that the white noise uses
  (``tau_c = 0`` gives the white noise ``sigma w_k`` back). Stationary from the first
  sample: ``var(n_k) = sigma^2`` and ``corr(n_k, n_(k+L)) = a^L``. Source: R. G. Brown,
  P. Y. C. Hwang, *Introduction to Random Signals and Applied Kalman Filtering*, 4th ed.,
  Wiley 2012 (the first-order Gauss-Markov process).
* **Periodic (cyclic) error**, from polarisation mixing and ghost reflections: a
  sinusoid of the *true* displacement, ``dy = A_pe sin(2 pi x / Lambda + phi)``, with
  ``Lambda = lambda / 2 = 316.5 nm`` for the first-order error of a single-pass He-Ne
  interferometer (``lambda / 4`` for the second order). Sources: P. L. M. Heydemann,
  "Determination and correction of quadrature fringe measurement errors in
  interferometers", Applied Optics 20(19):3382-3384, 1981; N. Bobroff, "Recent advances in
  displacement measuring interferometry", Meas. Sci. Technol. 4:907-926, 1993.

Why they could or could not produce the machine's signatures (the errors of the thesis's
Tables 4-9, Chapter 5): the loop tracks the measured ``y`` and the
metric (``metrics.position: measured``) uses the same ``y``, so a sensor error does not show
in ``r - y`` except as the noise floor: no to (a)-(d). The noise level sets the floor
(e RMSE = 1.05 sigma; the machine's 0.43-0.6 nm at <= 1 µm needs sigma ~ 0.45 nm), and the
thesis's Chapter-4 tables (3.3 nm RMSE) need sigma ~ 3.2 nm, which also sets Figure 60's
noise part (signature e, noise only). Coloured noise moves power to low frequencies, where
the loop follows it; a periodic error shows only in ``metrics.position: true``.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from npmdm_cli.models.parameters import Strict
from npmdm_cli.util.jit import kernel_function

TWO_PI = 2.0 * math.pi


def ar1_coefficient(sample_time_s: float, correlation_time_s: float) -> float:
    """``a = exp(-Ts / tau_c)``; 0 (white) when ``tau_c = 0``."""
    if correlation_time_s <= 0.0:
        return 0.0
    return math.exp(-sample_time_s / correlation_time_s)


def gauss_markov_noise(
    draws: np.ndarray, std: float, sample_time_s: float, correlation_time_s: float
) -> np.ndarray:
    """First-order Gauss-Markov noise from standard-normal ``draws`` (one per sample), in m.

    ``n_0 = sigma w_0`` and ``n_k = a n_(k-1) + sqrt(1 - a^2) sigma w_k``; written as the
    IIR filter ``b0 / (1 - a z^-1)`` with ``b0 = sqrt(1 - a^2) sigma`` and the initial
    condition that makes the first output ``sigma w_0`` (:func:`scipy.signal.lfilter`).
    """
    from scipy.signal import lfilter  # on use: the kernel imports this module, and white
    # noise needs no scipy.signal

    a = ar1_coefficient(sample_time_s, correlation_time_s)
    w = np.asarray(draws, dtype=np.float64)
    if w.size == 0:
        return w.copy()
    b0 = math.sqrt(1.0 - a * a) * std
    zi = np.array([(std - b0) * w[0]])
    out, _ = lfilter([b0], [1.0, -a], w, zi=zi)
    return np.ascontiguousarray(out)


@kernel_function(inline=False)
def periodic_error(x: float, amplitude_m: float, period_m: float, phase_rad: float) -> float:
    """``A_pe sin(2 pi x / Lambda + phi)`` (m) at the true position ``x``."""
    return amplitude_m * math.sin(TWO_PI * x / period_m + phase_rad)


class PeriodicErrorConfig(Strict):
    """Interferometer periodic error ``A sin(2 pi x / Lambda + phi)`` of the true position."""

    amplitude_m: float = Field(0.0, ge=0, le=1e-6, description="A; 0 = none")
    period_m: float = Field(316.5e-9, gt=0, le=1e-3, description="Lambda; He-Ne lambda/2")
    phase_rad: float = 0.0


__all__ = ["PeriodicErrorConfig", "ar1_coefficient", "gauss_markov_noise", "periodic_error"]
