"""The sine references of Section 5.1 and a set point, with analytic derivatives."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from npmdm_cli.models.references.moves import Profile


class UnitSine(NamedTuple):
    """``sin(w t + phase)``, ``cos(w t + phase)`` and ``w`` [rad/s] (:func:`unit_sine`)."""

    sin: np.ndarray
    cos: np.ndarray
    w: float


def sine(
    t: np.ndarray,
    amplitude_m: float,
    frequency_hz: float,
    phase_rad: float = 0.0,
    offset_m: float = 0.0,
) -> Profile:
    """Sine reference ``r = offset + A sin(2 pi f t + phase)`` and its derivatives.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    amplitude_m : float
        Amplitude A [m].
    frequency_hz : float
        Frequency f [Hz].
    phase_rad : float, optional
        Phase [rad], default 0.
    offset_m : float, optional
        Constant offset [m], default 0.

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Notes
    -----
    The references of the sine tests in thesis Section 5.1 (e.g. 1 mm amplitude at
    0.25-2 Hz). ``rd = A w cos(w t + phase)`` and ``rdd = -A w^2 sin(w t + phase)`` with
    ``w = 2 pi f``.
    """
    return scaled_sine(unit_sine(t, frequency_hz, phase_rad), amplitude_m, offset_m)


def unit_sine(t: np.ndarray, frequency_hz: float, phase_rad: float = 0.0) -> UnitSine:
    """``(sin, cos, w)`` of ``w t + phase`` with ``w = 2 pi f``: the amplitude-free part.

    The two transcendental passes of :func:`sine`; a sweep over the amplitude computes them
    once (``study.packing`` memoizes them) and scales them per amplitude with
    :func:`scaled_sine`, with the same numbers as :func:`sine`.
    """
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi * frequency_hz
    arg = w * t + phase_rad
    return UnitSine(np.sin(arg), np.cos(arg), w)


def scaled_sine(unit: UnitSine, amplitude_m: float, offset_m: float = 0.0) -> Profile:
    """:func:`sine` from its :func:`unit_sine`: ``r, rd, rdd`` (new arrays; ``unit`` is kept)."""
    sin, cos, w = unit
    return offset_m + amplitude_m * sin, amplitude_m * w * cos, -amplitude_m * w * w * sin


def constant(t: np.ndarray, value_m: float) -> Profile:
    """Constant reference ``r = value`` with zero derivatives.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    value_m : float
        Set point [m].

    Returns
    -------
    r, rd, rdd : numpy.ndarray
        Position [m], velocity [m/s] and acceleration [m/s^2], shaped like ``t``.

    Notes
    -----
    Useful for regulation runs and as the hold segment of the step references.
    """
    t = np.asarray(t, dtype=float)
    return np.full(t.shape, float(value_m)), np.zeros(t.shape), np.zeros(t.shape)
