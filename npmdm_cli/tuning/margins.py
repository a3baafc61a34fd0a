"""Stability margins of the nominal loop and the Lyapunov check of a design.

The nominal controller is the state feedback ``u = -k~' x~`` of Eq. (16)-(17) on the
integrator-extended plant ``x~' = A~ x~ + B~ u`` of Eq. (14). Broken at the plant input,
its loop transfer is

.. math:: L(s) = \\tilde k^T (sI - \\tilde A)^{-1} \\tilde B \\, e^{-s T_d},

with ``k~`` designed on the design model (Table 1) and ``A~, B~`` of the simulated plant
(Table 10, or a machine model's), so that the margins see the mismatch the simulation
has. ``T_d`` is the configured input and sensor delays plus half a sample for the
sample-and-hold. The differentiator of Eq. (4), friction and saturation are not in ``L``.
With ``A~, B~`` of the design model and no delay, LQR guarantees an infinite upward gain
margin, at least 6 dB downward and 60 degrees of phase (Safonov and Athans 1977): the
constraint binds through model mismatch and delay.

``loop: kernel`` of the constraint (:func:`kernel_margins`) takes the loop the kernel
closes instead, at the sample instants: the ZOH plant with an actuator lag, the delays, the
differentiator of Eq. (4), the integrator and the DOB of Eq. (32)-(34), broken at the plant
input, ``L(z) = (K(z) + Q P_n^-1(z)) P(z) / (1 - Q(z))`` (:mod:`.sampled_loop` derives it),
evaluated on ``z = e^{j w Ts}`` up to the Nyquist frequency; a closed loop with an
eigenvalue on or outside the unit circle has margins ``-inf``.

The gain margin is the smallest ``|20 log10 |L||`` at a phase crossover (upward or
downward), the phase margin ``180 + arg L`` at the smallest gain crossover's worst, both
found on a logarithmic frequency grid and refined by bisection.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from npmdm_cli.control.design import Design, extended_system
from npmdm_cli.study.designs import make_design
from npmdm_cli.tuning.sampled_loop import loop_of

#: Frequency grid of the search (rad/s): far below and above any crossover of the machine.
GRID_RAD_S = np.logspace(-3, 7, 4001)


@dataclass(frozen=True)
class Margins:
    """Gain margin (dB, inf without a phase crossover), phase margin (deg, inf without a
    gain crossover) and the crossover frequencies (rad/s, NaN without)."""

    gain_db: float
    phase_deg: float
    gain_crossover_rad_s: float
    phase_crossover_rad_s: float


def loop_response(
    a: np.ndarray, b: np.ndarray, k: np.ndarray, w: np.ndarray, delay_s: float = 0.0
) -> np.ndarray:
    """``L(jw) = k' (jwI - A)^-1 b exp(-jw T_d)`` at each frequency of ``w``."""
    n = a.shape[0]
    eye = np.eye(n)
    out = np.empty(len(w), dtype=complex)
    for i, wi in enumerate(np.atleast_1d(w)):
        out[i] = k @ np.linalg.solve(1j * wi * eye - a, b)
    return out * np.exp(-1j * np.atleast_1d(w) * delay_s)


def response_margins(
    resp: Callable[[np.ndarray], np.ndarray], w: np.ndarray, delay_s: float = 0.0
) -> Margins:
    """Gain and phase margins of ``L(jw) = resp(w) e^{-jw T_d}`` (negative feedback) on the
    increasing frequency grid ``w`` (rad/s), each crossover refined by bisection."""
    mag = np.abs(resp(w))
    ph = np.unwrap(np.angle(resp(w))) - w * delay_s  # the delay's phase added unwrapped
    turns = math.ceil(ph[0] / (2 * math.pi))  # the first value into (-2 pi, 0]
    ph = ph - 2 * math.pi * turns

    def mag_at(x: float) -> float:
        return float(np.abs(resp(np.array([x]))[0]))

    def ph_at(x: float) -> float:
        # continue the grid's unwrapping: the nearest branch to the neighbouring grid value
        i = min(int(np.searchsorted(w, x)), len(w) - 1)
        raw = float(np.angle(resp(np.array([x]))[0]))
        raw += 2 * math.pi * round((ph[i] + w[i] * delay_s - raw) / (2 * math.pi))
        return raw - x * delay_s

    pm, w_gc = math.inf, math.nan
    lm = np.log(mag)
    for i in np.nonzero(np.sign(lm[:-1]) != np.sign(lm[1:]))[0]:
        x = brentq(lambda t: math.log(mag_at(t)), w[i], w[i + 1], xtol=1e-12, rtol=1e-12)
        p = 180.0 + math.degrees(ph_at(x))
        p = (p + 180.0) % 360.0 - 180.0  # the margin to the nearest -180 deg branch
        if abs(p) < abs(pm):
            pm, w_gc = p, x
    gm, w_pc = math.inf, math.nan
    top = int(ph.max() / (2 * math.pi)) + 1 if ph.max() > math.pi else 0
    for branch in range(top, -int(abs(ph).max() / (2 * math.pi)) - 3, -1):
        if branch == 0:
            continue
        level = (2 * branch + (1 if branch < 0 else -1)) * math.pi  # -pi, -3 pi, ...; pi, ...
        d = ph - level
        for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
            x = brentq(lambda t, lv=level: ph_at(t) - lv, w[i], w[i + 1], xtol=1e-12, rtol=1e-12)
            g = -20.0 * math.log10(mag_at(x))
            if abs(g) < abs(gm):
                gm, w_pc = abs(g), x
    return Margins(gm, pm, w_gc, w_pc)


def loop_margins(a: np.ndarray, b: np.ndarray, k: np.ndarray, delay_s: float = 0.0) -> Margins:
    """Gain and phase margins of ``L(s) = k' (sI - A)^-1 b e^{-s T_d}`` (negative feedback)."""
    a, b, k = (np.asarray(x, dtype=float) for x in (a, b, k))
    return response_margins(lambda w: loop_response(a, b, k, w, 0.0), GRID_RAD_S, delay_s)


def nominal_margins(scenario) -> Margins:
    """Margins of a scenario's nominal loop: ``k~`` from its design, ``A~, B~`` from its
    plant (an :class:`~npmdm_cli.config.schema.ExperimentConfig`)."""
    design = make_design(scenario)
    at, bt, _ = extended_system(scenario.plant.resolved())
    delay = (
        scenario.plant.input_delay_samples + scenario.sensor.delay_samples + 0.5
    ) * scenario.sample_time_s
    return loop_margins(at, bt, design.k_tilde, delay)


def kernel_margins(scenario, ctrl=None, lag_s: float | None = None) -> Margins:
    """Margins of the scenario's sampled loop with its DOB and an actuator lag ``lag_s``
    (None: the plant's own, :func:`~npmdm_cli.tuning.sampled_loop.loop_of`); ``-inf``
    when the closed loop is unstable. Grid: :data:`GRID_RAD_S` below the Nyquist frequency."""
    loop = loop_of(scenario, ctrl, lag_s=lag_s)
    if np.abs(np.linalg.eigvals(loop.closed_loop())).max() >= 1.0:
        return Margins(-math.inf, -math.inf, math.nan, math.nan)
    nyquist = math.pi / loop.ts * (1.0 - 1e-9)
    w = np.append(GRID_RAD_S[GRID_RAD_S < nyquist], nyquist)
    return response_margins(loop.frequency_response, w)


def constraint_margins(scenario, ctrl, spec) -> Margins:
    """The margins the constraint ``spec`` (:class:`~npmdm_cli.tuning.config.Margins`) asks
    for: of the state-feedback loop, or of the kernel's loop with its ``lag_s``."""
    if spec.loop == "kernel":
        return kernel_margins(scenario, ctrl, spec.lag_s)
    return nominal_margins(scenario)


def lyapunov_ok(design: Design) -> bool:
    """Whether ``P`` of Eq. (44) is symmetric positive definite (the laws' ``s = e'PB~``)."""
    try:
        return bool(np.linalg.eigvalsh(0.5 * (design.P + design.P.T)).min() > 0)
    except np.linalg.LinAlgError:
        return False


__all__ = [
    "Margins",
    "constraint_margins",
    "kernel_margins",
    "loop_margins",
    "loop_response",
    "lyapunov_ok",
    "nominal_margins",
    "response_margins",
]
