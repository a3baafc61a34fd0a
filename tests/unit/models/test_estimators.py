"""Tests of npmdm_cli.models.estimators: the differentiator (Eq. 4) and the classical DOB (Eq. 32-34).

References are the continuous transfer functions of the thesis, evaluated in numpy:
``G_a(s) = s/(tau s + 1)^2`` (Eq. 4), its "second derivative" ``s^2/(tau s + 1)^2``
(Section 1.4.3), ``Q(s) = 1/(tau_q s + 1)^2`` (Eq. 33) and ``P_n(s) = k_m k_r/(m s^2 + d s + c)``
(Eq. 32, which prints k_m alone; k_r = 1 in Table 1). Discrete responses are evaluated directly
from the state-space matrices, ``C (zI - A)^-1 B + D`` at ``z = exp(j w Ts)`` (cross-checked
once against scipy.signal.dfreqresp, which goes through a polynomial form and loses accuracy
for the biproper outputs).

Frequencies: 0.1 Hz up to 0.1 of the Nyquist frequency (500 Hz at Ts = 1e-4 s), log-spaced.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models.estimators import (
    classical_dob_ss,
    differentiator_ss,
    discretise,
    tau_from_cutoff_hz,
)
from npmdm_cli.models.parameters import TABLE1, TABLE10
from npmdm_cli.study import simulation as S

TS = 1e-4  # Section 1.4.1
TAU = 1.0 / (2.0 * math.pi * 1000.0)  # "cutoff frequency (1/tau) set at 1 kHz", read as 1 kHz
W = np.geomspace(2 * np.pi * 0.1, 0.1 * np.pi / TS, 40)  # rad/s, up to 0.1 Nyquist
S_JW = 1j * W


def _dfr(a, b, c, d, w=W, ts=TS):
    """Discrete frequency response of one input/output pair, straight from the matrices."""
    z = np.exp(1j * w * ts)
    eye = np.eye(a.shape[0])
    return np.array([(c @ np.linalg.solve(zz * eye - a, b) + d)[0, 0] for zz in z])


def _cfr(a, b, c, d, w=W):
    eye = np.eye(a.shape[0])
    return np.array([(c @ np.linalg.solve(1j * ww * eye - a, b) + d)[0, 0] for ww in w])


def _mag_err(h, ref):
    return np.abs(np.abs(h) / np.abs(ref) - 1.0)


def test_tau_from_cutoff():
    """tau = 1/(2 pi f_c): 1 kHz -> 1.5915e-4 s; the other reading 1/tau = 1000 rad/s is 159.15 Hz."""
    assert tau_from_cutoff_hz(1000.0) == 1.0 / (2.0 * math.pi * 1000.0)
    assert tau_from_cutoff_hz(1000.0) == pytest.approx(1.5915494e-4, rel=1e-7)
    assert tau_from_cutoff_hz(1000.0 / (2 * math.pi)) == pytest.approx(1e-3, rel=1e-15)


# ---- continuous realisations ------------------------------------------------------------------------


def test_differentiator_continuous_realisation():
    """differentiator_ss: output 0 is G_a (Eq. 4), output 1 is s^2/(tau s+1)^2.

    rtol 1e-12 for the velocity; 1e-7 for the acceleration, whose state-space evaluation at
    0.1 Hz cancels D = 1/tau^2 = 4e7 against the dynamic part to leave w^2 = 0.4 (measured 1e-8).
    """
    a, b, c, d = differentiator_ss(TAU)
    den = (TAU * S_JW + 1.0) ** 2
    np.testing.assert_allclose(_cfr(a, b, c[:1], d[:1]), S_JW / den, rtol=1e-12)
    np.testing.assert_allclose(_cfr(a, b, c[1:], d[1:]), S_JW**2 / den, rtol=1e-7)
    # and via scipy.signal.ss2tf: G_a = (s / tau^2) / (s^2 + 2 s / tau + 1 / tau^2); the
    # coefficients come out to rounding of 1/tau^2 = 3.9e7 (atol 1e-8 of it, measured 1.2e-9)
    num, dencoef = signal.ss2tf(a, b, c[:1], d[:1])
    np.testing.assert_allclose(num[0], [0.0, 1.0 / TAU**2, 0.0], rtol=1e-12, atol=1e-8 / TAU**2)
    np.testing.assert_allclose(dencoef, [1.0, 2.0 / TAU, 1.0 / TAU**2], rtol=1e-14)


@pytest.mark.parametrize("table", [TABLE1, TABLE10], ids=["table1", "table10"])
def test_dob_continuous_transfer_functions(table):
    """classical_dob_ss: y -> d_hat is Q/P_n and u -> d_hat is -Q (Eq. 32-33, w_c = 1000 rad/s).

    Eq. (32) prints P_n = k_m/(m s^2 + d s + c); the code uses k_m k_r so that P_n is the model
    of Eq. (2). For Table 1 (k_r = 1) both are the same; Table 10 (k_r = 1.2) pins k_m k_r.
    rtol 1e-10 on the frequency response, 1e-12 on the polynomial coefficients.
    """
    wc = 1000.0
    a, b, c, d = classical_dob_ss(table, wc)
    g = table.motor_constant_N_per_A * table.resistance_coefficient
    q = 1.0 / (S_JW / wc + 1.0) ** 2
    pn = g / (table.mass_kg * S_JW**2 + table.damping_N_s_per_m * S_JW + table.stiffness_N_per_m)
    np.testing.assert_allclose(_cfr(a, b[:, :1], c, d[:, :1]), q / pn, rtol=1e-10)
    np.testing.assert_allclose(_cfr(a, b[:, 1:], c, d[:, 1:]), -q, rtol=1e-10)
    # scipy.signal.ss2tf, input by input, against the polynomials of Eq. (32)-(33)
    den_q = np.array([1.0 / wc**2, 2.0 / wc, 1.0])  # (tau s + 1)^2, tau = 1/w_c
    num_y, den = signal.ss2tf(a, b, c, d, input=0)
    num_u, den_u = signal.ss2tf(a, b, c, d, input=1)
    np.testing.assert_allclose(den, den_q / den_q[0], rtol=1e-12)
    np.testing.assert_allclose(den_u, den_q / den_q[0], rtol=1e-12)
    want_y = (
        np.array([table.mass_kg, table.damping_N_s_per_m, table.stiffness_N_per_m]) / g / den_q[0]
    )
    np.testing.assert_allclose(num_y[0], want_y, rtol=1e-12)
    np.testing.assert_allclose(num_u[0], [0.0, 0.0, -1.0 / den_q[0]], rtol=1e-12, atol=1e-6)


# ---- discretised differentiator ----------------------------------------------------------------------


def test_bilinear_velocity_output_matches_Ga_within_1pct():
    """Bilinear (Tustin) velocity output vs G_a(jw) (Eq. 4): |.| within 1 % up to 0.1 Nyquist
    (measured 0.50 %, the frequency warping), and exactly G_a at the warped frequency
    2/Ts tan(w Ts/2) (rtol 1e-9)."""
    f = discretise(differentiator_ss(TAU), TS, "bilinear")
    h = _dfr(f.A, f.B, f.C[:1], f.D[:1])
    assert _mag_err(h, S_JW / (TAU * S_JW + 1.0) ** 2).max() < 1e-2
    sw = 1j * 2.0 / TS * np.tan(W * TS / 2.0)
    np.testing.assert_allclose(h, sw / (TAU * sw + 1.0) ** 2, rtol=1e-9)
    # cross-check the direct evaluation with scipy.signal.dfreqresp (velocity output only)
    sysd = signal.StateSpace(f.A, f.B, f.C[:1], f.D[:1], dt=TS)
    _, h_scipy = signal.dfreqresp(sysd, W * TS)
    np.testing.assert_allclose(h_scipy.ravel(), h, rtol=1e-8)


def test_bilinear_acceleration_output_matches_s2_filter():
    """Bilinear acceleration output vs (jw)^2/(tau jw+1)^2: within 1 % up to 0.05 Nyquist and
    1.5 % up to 0.1 Nyquist (measured 1.33 %: the warping enters squared through s^2);
    exactly the warped response to rtol 1e-6 (the biproper form cancels ~1e8 against 1)."""
    f = discretise(differentiator_ss(TAU), TS, "bilinear")
    h = _dfr(f.A, f.B, f.C[1:], f.D[1:])
    err = _mag_err(h, S_JW**2 / (TAU * S_JW + 1.0) ** 2)
    assert err[W <= 0.05 * np.pi / TS].max() < 1e-2
    assert err.max() < 1.5e-2
    sw = 1j * 2.0 / TS * np.tan(W * TS / 2.0)
    np.testing.assert_allclose(h, sw**2 / (TAU * sw + 1.0) ** 2, rtol=1e-6)


def test_zoh_velocity_output_has_the_exact_zoh_gain_bias():
    """ZOH velocity output: G_a(jw) times the ZOH gain ((x/2)/sinh(x/2))^2, x = Ts/tau = 0.628.

    The brief's "within 1 %" does NOT hold for ZOH at this tau/Ts: ZOH-discretising
    s/(tau s+1)^2 gives (1 - z^-1) Z{t e^{-t/tau}/tau^2}, whose low-frequency derivative gain is
    x^2 e^{-x}/(1-e^{-x})^2 = 0.96774: the velocity estimate is 3.2 % low at every low frequency.
    We pin that: at 0.1 Hz the ratio equals the formula to 1e-6, and up to 0.1 Nyquist the
    magnitude stays within 1 % of the biased G_a (measured 0.4 %) and within 3.5 % of G_a.
    """
    f = discretise(differentiator_ss(TAU), TS, "zoh")
    h = _dfr(f.A, f.B, f.C[:1], f.D[:1])
    ga = S_JW / (TAU * S_JW + 1.0) ** 2
    x = TS / TAU
    bias = ((x / 2.0) / math.sinh(x / 2.0)) ** 2
    assert bias == pytest.approx(0.96774, abs=1e-5)
    assert abs(h[0]) / abs(ga[0]) == pytest.approx(bias, rel=1e-6)
    assert _mag_err(h, bias * ga).max() < 1e-2
    assert _mag_err(h, ga).max() < 3.5e-2
    assert _mag_err(h, ga).min() > 2.5e-2  # i.e. never within 1 %: the bias is systematic


@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,
    reason="BUG (fidelity): the ZOH-discretised acceleration output (biproper, D = 1/tau^2) adds "
    "~D Ts/2 * s to s^2: at 0.1 Hz it is 3790x the true second derivative. A property of ZOH, "
    "not fixable: the default is now 'bilinear' and config rejects derivatives='filter' with 'zoh'",
)
def test_zoh_acceleration_output_matches_s2_filter():
    f = discretise(differentiator_ss(TAU), TS, "zoh")
    h = _dfr(f.A, f.B, f.C[1:], f.D[1:])
    assert _mag_err(h, S_JW**2 / (TAU * S_JW + 1.0) ** 2).max() < 1.5e-2


def test_discretise_zoh_matches_expm():
    """discretise(..., 'zoh') is the block-exponential ZOH of the continuous matrices (rtol 1e-12)."""
    from scipy.linalg import expm

    a, b, c, d = differentiator_ss(TAU)
    blk = np.zeros((3, 3))
    blk[:2, :2] = a
    blk[:2, 2:] = b
    e = expm(blk * TS)
    f = discretise((a, b, c, d), TS, "zoh")
    np.testing.assert_allclose(f.A, e[:2, :2], rtol=1e-12, atol=1e-12 * np.abs(e[:2, :2]).max())
    np.testing.assert_allclose(f.B, e[:2, 2:], rtol=1e-12, atol=1e-12 * np.abs(e[:2, 2:]).max())
    np.testing.assert_array_equal(f.C, c)
    np.testing.assert_array_equal(f.D, d)


# ---- discretised DOB, as the kernel gets it --------------------------------------------------------


def _kernel_dob():
    """The DOB matrices simulation.prepare hands to the kernel (classical, w_c = 1000 rad/s)."""
    cfg = ExperimentConfig(
        duration_s=0.01,
        controllers=["pi_sfc"],
        reference={"kind": "constant"},
        dob={"kind": "classical", "cutoff_rad_s": 1000.0},
    )
    return tuple(S.prepare(cfg, cfg.controllers[0], noise_seed=0).kernel.filters.dob)


def _dob_refs():
    g = TABLE1.motor_constant_N_per_A * TABLE1.resistance_coefficient
    q = 1.0 / (S_JW / 1000.0 + 1.0) ** 2
    pn = g / (TABLE1.mass_kg * S_JW**2 + TABLE1.damping_N_s_per_m * S_JW + TABLE1.stiffness_N_per_m)
    return q / pn, -q


def test_kernel_dob_u_path_matches_minus_Q():
    """u -> d_hat of the kernel's discrete DOB vs -Q(jw) (Eq. 33): |.| within 2 % up to 0.1
    Nyquist (measured 0.4 % with the current ZOH, 1.5 % with Tustin, its warping); Q is
    strictly proper, so ZOH only adds a delay here."""
    a, b, c, d = _kernel_dob()
    _, ref_u = _dob_refs()
    h = _dfr(a, b[:, 1:], c, d[:, 1:])
    assert _mag_err(h, ref_u).max() < 2e-2
    assert abs(h[0] / ref_u[0] - 1.0) < 1e-3  # and the complex value at 0.1 Hz


def test_kernel_dob_y_path_matches_Q_over_Pn():
    """y -> d_hat of the kernel's discrete DOB vs Q(jw)/P_n(jw) (Eq. 32-33) within 1 %."""
    a, b, c, d = _kernel_dob()
    ref_y, _ = _dob_refs()
    h = _dfr(a, b[:, :1], c, d[:, :1])
    assert _mag_err(h, ref_y).max() < 1e-2


def test_bilinear_dob_y_path_matches_Q_over_Pn():
    """The proposed fix: the Tustin DOB's y-path is Q/P_n within 1 % up to 0.1 Nyquist
    (measured 0.15 %) and to 1e-8 at 0.1 Hz; its u-path is -Q within 2 % (measured 1.5 %)."""
    f = discretise(classical_dob_ss(TABLE1, 1000.0), TS, "bilinear")
    ref_y, ref_u = _dob_refs()
    hy = _dfr(f.A, f.B[:, :1], f.C, f.D[:, :1])
    hu = _dfr(f.A, f.B[:, 1:], f.C, f.D[:, 1:])
    assert _mag_err(hy, ref_y).max() < 1e-2
    assert abs(hy[0] / ref_y[0] - 1.0) < 1e-8
    assert _mag_err(hu, ref_u).max() < 2e-2
