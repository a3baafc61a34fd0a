"""Linear filters of the controller: the differentiator (Eq. 4), the classical DOB (Eq. 32-34)
and the simple noise-reduction DOB of the outlook (Chapter 6, Figure 59).

Each filter is built as a continuous state-space realisation and discretised once with
:func:`scipy.signal.cont2discrete`; the kernel only multiplies small matrices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from npmdm_cli.models.parameters import PlantParameters


@dataclass(frozen=True)
class DiscreteFilter:
    """``z[k+1] = A z[k] + B w[k]``, ``y[k] = C z[k] + D w[k]`` (numpy arrays, 2-D)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray


def tau_from_cutoff_hz(cutoff_hz: float) -> float:
    """``tau = 1 / (2 pi f_c)``: our reading of "cutoff frequency (1/tau) set at 1 kHz".

    Section 1.4.3 writes the cutoff as ``1/tau`` but gives it in kHz. We read "1 kHz" as a
    frequency in hertz, so ``1/tau = 2 pi 1000 rad/s`` (corner at 1 kHz in the Bode plot of
    Figure 5). The other reading, ``1/tau = 1000 rad/s`` (159 Hz), is ``cutoff_hz = 159.15``.
    """
    return 1.0 / (2.0 * math.pi * cutoff_hz)


def differentiator_ss(tau: float) -> tuple[np.ndarray, ...]:
    """Continuous realisation of ``1/(tau s + 1)^2`` with velocity and acceleration outputs.

    States ``z = [z1, z2]`` with ``z1 = w/(tau s+1)^2`` and ``z2 = z1'``; output 0 is
    ``z2 = G_a(s) w`` with ``G_a(s) = s/(tau s + 1)^2`` (Eq. 4), output 1 is
    ``z2' = s^2/(tau s+1)^2 w``, the "second derivative" used for accelerations (Section 1.4.3).
    """
    t2 = tau * tau
    a = np.array([[0.0, 1.0], [-1.0 / t2, -2.0 / tau]])
    b = np.array([[0.0], [1.0 / t2]])
    c = np.array([[0.0, 1.0], [-1.0 / t2, -2.0 / tau]])
    d = np.array([[0.0], [1.0 / t2]])
    return a, b, c, d


def classical_dob_ss(nominal: PlantParameters, wc_rad_s: float) -> tuple[np.ndarray, ...]:
    """Continuous realisation of the classical DOB, Eq. (32)-(34), inputs ``[y, u]``.

    ``d_hat = Q(s) [P_n(s)^-1 y - u]`` with ``Q = 1/(tau s + 1)^2``, ``tau = 1/w_c`` and
    ``P_n = k_m k_r / (m s^2 + d s + c)``. Eq. (32) prints ``k_m`` alone; with Table 1's
    ``k_r = 1`` that is the same, and ``k_m k_r`` keeps P_n equal to the model of Eq. (2).
    The output is ``u_dob``, subtracted from the control (Figure 6): ``u = u_n - u_ad - u_dob``.
    Observable canonical form, so both inputs share the states.
    """
    tau = 1.0 / wc_rad_s
    p1, p0 = 2.0 / tau, 1.0 / tau**2
    g = nominal.motor_constant_N_per_A * nominal.resistance_coefficient
    # Q P_n^-1 = (a2 s^2 + a1 s + a0) / (s^2 + p1 s + p0)
    a2 = nominal.mass_kg / g * p0
    a1 = nominal.damping_N_s_per_m / g * p0
    a0 = nominal.stiffness_N_per_m / g * p0
    a = np.array([[-p1, 1.0], [-p0, 0.0]])
    b = np.array([[a1 - a2 * p1, 0.0], [a0 - a2 * p0, -p0]])
    c = np.array([[1.0, 0.0]])
    d = np.array([[a2, 0.0]])
    return a, b, c, d


def _snr_dob_core(nominal: PlantParameters, tau: float) -> tuple[np.ndarray, ...]:
    """The SNR-DOB as an interconnection; inputs ``[y, u]``, outputs ``[d_hat, y_hat]``.

    States ``[q1, q2, p, p', f]``: the DOB filter ``d_hat = Q_d (P_n^-1 y - u)`` (observable
    form, as :func:`classical_dob_ss`), the nominal model ``p = P_n (u + d_hat)`` (position and
    velocity) and the noise filter ``f = Q_n (y - p)``; ``y_hat = p + f``.
    """
    g = nominal.motor_constant_N_per_A * nominal.resistance_coefficient
    m, dmp, k = nominal.mass_kg, nominal.damping_N_s_per_m, nominal.stiffness_N_per_m
    p1, p0 = 3.0 / tau, 2.0 / tau**2  # Q_d = p0 / (s^2 + p1 s + p0)
    a2, a1, a0 = m / g * p0, dmp / g * p0, k / g * p0  # Q_d P_n^-1 = (a2 s^2 + a1 s + a0) / (.)
    aq = np.array([[-p1, 1.0], [-p0, 0.0]])
    bq = np.array([[a1 - a2 * p1, 0.0], [a0 - a2 * p0, -p0]])
    cq = np.array([1.0, 0.0])
    dq = np.array([a2, 0.0])
    wn = 2.0 / tau  # Q_n = wn / (s + wn)
    a = np.zeros((5, 5))
    b = np.zeros((5, 2))
    a[:2, :2] = aq
    b[:2] = bq
    # p'' = (g (u + d_hat) - d p' - c p) / m,  d_hat = cq q + dq [y, u]
    a[2, 3] = 1.0
    a[3, :2] = g / m * cq
    a[3, 2] = -k / m
    a[3, 3] = -dmp / m
    b[3] = g / m * (dq + np.array([0.0, 1.0]))
    # f' = wn (y - p - f)
    a[4, 2] = -wn
    a[4, 4] = -wn
    b[4, 0] = wn
    c = np.zeros((2, 5))
    c[0, :2] = cq
    c[1, 2] = 1.0
    c[1, 4] = 1.0
    d = np.zeros((2, 2))
    d[0] = dq
    return a, b, c, d


def snr_dob_ss(nominal: PlantParameters, wc_rad_s: float) -> tuple[np.ndarray, ...]:
    """Continuous realisation of the simple noise-reduction DOB (SNR-DOB, thesis Ch. 6, Fig. 59).

    Inputs ``[y, u]`` (raw measurement, plant input), outputs ``[u_dob, y_hat]``:

    * ``u_dob = d_hat = Q_d(s) [P_n(s)^-1 y - u]``, ``Q_d = 2/((tau s + 2)(tau s + 1))``, which
      replaces ``Q`` of the classical DOB (``u = u_n - u_ad - u_dob`` as there);
    * ``y_hat = P_n (u + d_hat) + Q_n(s) [y - P_n (u + d_hat)]``, ``Q_n = 2/(tau s + 2)``: the
      measurement the outer-loop controller receives instead of ``y``, i.e. the nominal model
      driven by the compensated input, corrected by the low-passed residual;

    ``tau = 1/w_c`` and ``P_n = k_m k_r / (m s^2 + d s + c)`` as in :func:`classical_dob_ss`.
    As transfer functions: ``y_hat = F y + (1 - F) P_n u`` with
    ``F = 1 - (1 - Q_n)(1 - Q_d) = Q_n + (1 - Q_n) Q_d``.

    Q_n and Q_d are the thesis's (Ch. 6); where they act is our reconstruction, as neither
    Figure 59 nor its source [10] is available. Relative degrees: ``Q_d`` needs >= 2 (that of
    P_n) so that ``Q_d P_n^-1`` is proper, ``Q_n`` >= 1 so that ``F`` (relative degree 1) cuts
    the noise. With ``P = P_n`` and ``u = u_c - d_hat`` (``d`` input disturbance, ``n`` noise):
    ``y = P_n u_c + P_n (1 - Q_d) d - Q_d n`` and ``y_hat = y + F n - (1 - Q_n)(1 - Q_d) P_n d``:
    at low frequency the loop sees the nominal plant, rejects ``d`` and ``y_hat = y``; at high
    frequency the controller gets the noise only through ``F ~ Q_n``.

    States: 0-4 are one copy of the interconnection driven by ``y`` alone, 5-9 a copy driven
    by ``u`` alone (:data:`SNR_DOB_Y_STATES`), so that each input path can be discretised with
    its own method (:func:`discretise_snr_dob`).
    """
    a5, b5, c5, d5 = _snr_dob_core(nominal, 1.0 / wc_rad_s)
    a = np.zeros((10, 10))
    b = np.zeros((10, 2))
    a[:5, :5] = a5
    a[5:, 5:] = a5
    b[:5, 0] = b5[:, 0]
    b[5:, 1] = b5[:, 1]
    c = np.hstack([c5, c5])
    return a, b, c, d5.copy()


#: Number of states of :func:`snr_dob_ss` driven by ``y`` (the first ones).
SNR_DOB_Y_STATES = 5


def discretise_snr_dob(
    ss: tuple[np.ndarray, ...], sample_time_s: float, y_method: str = "bilinear"
) -> DiscreteFilter:
    """Discretise :func:`snr_dob_ss` path by path: ``u`` by ZOH, ``y`` by ``y_method``.

    ``u`` is held by the DAC, so ZOH is exact for the ``u`` columns and keeps their
    feed-through zero (the kernel has only the previous ``u`` when it forms ``y_hat``).
    ``y`` is a sample of a continuous signal; ZOH would treat it as a staircase, i.e. delay
    it by ``Ts/2`` against the model path, a ``Ts/2 * r_dot`` tracking error once ``y_hat``
    closes the loop (31 nm at 0.63 mm/s), so the ``y`` columns default to Tustin.
    """
    a, b, c, d = ss
    ny = SNR_DOB_Y_STATES
    fy = discretise((a[:ny, :ny], b[:ny, :1], c[:, :ny], d[:, :1]), sample_time_s, y_method)
    fu = discretise((a[ny:, ny:], b[ny:, 1:], c[:, ny:], d[:, 1:]), sample_time_s, "zoh")
    n = a.shape[0]
    ad = np.zeros((n, n))
    bd = np.zeros((n, 2))
    ad[:ny, :ny], ad[ny:, ny:] = fy.A, fu.A
    bd[:ny, :1], bd[ny:, 1:] = fy.B, fu.B
    cd = np.ascontiguousarray(np.hstack([fy.C, fu.C]))
    dd = np.ascontiguousarray(np.hstack([fy.D, fu.D]))
    return DiscreteFilter(ad, bd, cd, dd)


def discretise(ss: tuple[np.ndarray, ...], sample_time_s: float, method: str) -> DiscreteFilter:
    """Discretise ``(A, B, C, D)`` with :func:`scipy.signal.cont2discrete`."""
    from scipy import signal  # imported on use: scipy.signal costs seconds at start-up

    ad, bd, cd, dd, _ = signal.cont2discrete(ss, sample_time_s, method=method)
    return DiscreteFilter(np.asarray(ad), np.asarray(bd), np.asarray(cd), np.asarray(dd))
