"""The kernel's linear loop at the sample instants, broken at the plant input.

The compiled loop (:mod:`npmdm_cli.engine.loop`) is a sampled-data system: per sample it
reads ``y_k``, forms ``u_k`` and holds it over ``[t_k, t_k + Ts]`` (ZOH). With the adaptive
term, the saturation, friction and the reference left out (``u_ad = 0``, ``r = 0``) it is
linear, and at the sample instants it is *exactly* a discrete system: the plant of
Eq. (2a) (its linear part, ``A, B`` of the simulated plant) with an optional first-order
actuator lag ``tau_a i' = u_d - i`` and force gain ``lambda_a``, ZOH-discretised by the
matrix exponential, behind the configured input and sensor delays (``z^-n_u``,
``z^-n_y``); the controller as the kernel runs it:

* ``v_k`` from the Tustin differentiator ``G_a`` of Eq. (4) on ``y_k`` (or the true
  velocity with ``estimator.velocity: true``),
* ``x_I[k+1] = x_I[k] - Ts y_k`` (forward Euler of Eq. 8 with ``r = 0``),
* ``u_n = -k~' [y, v, x_I]`` (Eq. 12/17; the feed-forward of Eq. 31 acts on ``r`` only),
* the DOB of Section 1.4.7, Eq. (32)-(34), Tustin-discretised (:mod:`npmdm_cli.control.dob`):
  ``u_dob = Q (P_n^-1 y - u)`` with ``Q`` of Eq. (33) and ``P_n`` of Eq. (32), and
  ``u = u_n - u_dob``, which the kernel solves for ``u`` through the filter's feed-through
  ``D_u`` (``u = (u_n - C z - D_y y) / (1 + D_u)``); the SNR-DOB's ``y_hat`` likewise.

Written with discrete transfer functions (``z = e^{j w Ts}``), ``K(z) = k_1 + k_2 G_a(z) -
k_3 Ts / (z - 1)`` the state feedback through the differentiator and integrator and
``P(z)`` the ZOH plant with lag and delays, the controller is
``u = -K y - Q (P_n^-1 y - u)``, i.e. ``(1 - Q) u = -(K + Q P_n^-1) y``, and the loop
broken at the plant input (negative feedback, ``u = -L u_in``) is

.. math:: L(z) = \\frac{\\left(K(z) + Q(z) P_n^{-1}(z)\\right) P(z)}{1 - Q(z)},

with ``Q P_n^-1`` and ``Q`` the DOB filter's ``y`` and ``-u`` columns. Without a DOB
(``Q = 0``) it is ``K(z) P(z)``, the sampled form of ``k~' (sI - A~)^-1 B~``.
:func:`loop_of` builds both sides as state space by superposition on the very step the
kernel takes, so that ``L(z)`` (:meth:`SampledLoop.response`) and the closed loop's
matrix (:meth:`SampledLoop.closed_loop`) come from one set of equations; the tests check
``L`` against the product of transfer functions above, and the closed loop's eigenvalues
against the Nyquist criterion on ``L``.

Not in ``L``: the adaptive term ``u_ad`` (time-varying), friction beyond the plant's
linear damping, the saturation, quantisation; the observer of Ch. 6, a second mass and
the position force (whose linear term is a stiffness the loop lacks) are refused
(:func:`loop_of`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from npmdm_cli.config.errors import ConfigError
from npmdm_cli.models.plant_setup import state_space
from npmdm_cli.study.designs import make_design
from npmdm_cli.study.packing import filters, nominal_inputs

#: DOB kinds with a filter in the loop (``none`` has a placeholder the kernel does not use).
DOB_IN_LOOP = ("classical", "snr")


@dataclass(frozen=True)
class SampledLoop:
    """Plant ``x+ = Ap x + Bp u``, ``y = Cp x`` (rows: measured position, true velocity)
    and controller ``s+ = Ac s + Bc y``, ``u = Cc s + Dc y``, at sample time ``ts``."""

    ap: np.ndarray
    bp: np.ndarray
    cp: np.ndarray
    ac: np.ndarray
    bc: np.ndarray
    cc: np.ndarray
    dc: np.ndarray
    ts: float

    def response(self, z: np.ndarray) -> np.ndarray:
        """``L(z) = -C(z) P(z)`` at each (complex) ``z``: the loop broken at the plant input."""
        z = np.atleast_1d(np.asarray(z, dtype=complex))
        out = np.empty(len(z), dtype=complex)
        ip, ic = np.eye(self.ap.shape[0]), np.eye(self.ac.shape[0])
        for i, zi in enumerate(z):
            p = self.cp @ np.linalg.solve(zi * ip - self.ap, self.bp)  # (ny, 1)
            c = self.cc @ np.linalg.solve(zi * ic - self.ac, self.bc) + self.dc  # (1, ny)
            out[i] = -(c @ p)[0, 0]
        return out

    def frequency_response(self, w: np.ndarray) -> np.ndarray:
        """``L(e^{j w Ts})`` at the angular frequencies ``w`` (rad/s, below Nyquist)."""
        return self.response(np.exp(1j * np.asarray(w, dtype=float) * self.ts))

    def closed_loop(self) -> np.ndarray:
        """The closed loop's state matrix over ``[plant, controller]`` states."""
        ap, bp, cp, ac, bc, cc, dc = self.ap, self.bp, self.cp, self.ac, self.bc, self.cc, self.dc
        top = np.hstack([ap + bp @ dc @ cp, bp @ cc])
        bottom = np.hstack([bc @ cp, ac])
        return np.vstack([top, bottom])


def zoh_plant(
    a: np.ndarray, b: np.ndarray, ts: float, lag_s: float, gain: float
) -> tuple[np.ndarray, np.ndarray]:
    """ZOH discretisation of ``x' = A x + lambda B i``, ``tau i' = u - i`` (no lag: ``i = u``).

    States ``[x1, x2]`` or ``[x1, x2, i]``; the matrix exponential of the block
    ``[[A_c, B_c], [0, 0]]`` (exact for a held input)."""
    if lag_s > 0.0:
        ac = np.zeros((3, 3))
        ac[:2, :2] = a
        ac[:2, 2] = gain * b[:, 0]
        ac[2, 2] = -1.0 / lag_s
        bc = np.array([0.0, 0.0, 1.0 / lag_s])
    else:
        ac, bc = a, gain * b[:, 0]
    n = ac.shape[0]
    blk = np.zeros((n + 1, n + 1))
    blk[:n, :n] = ac
    blk[:n, n] = bc
    e = expm(blk * ts)
    return e[:n, :n], e[:n, n:]


def plant_side(
    a: np.ndarray,
    b: np.ndarray,
    ts: float,
    *,
    lag_s: float = 0.0,
    gain: float = 1.0,
    u_delay: int = 0,
    y_delay: int = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(Ap, Bp, Cp)`` of the ZOH plant behind ``u_delay`` and ``y_delay`` samples.

    States ``[x, u_{k-1} ... u_{k-n_u}, x1(t_{k-1}) ... x1(t_{k-n_y})]``, as the kernel's
    delay lines: the plant is driven by ``u_{k-n_u}`` and ``y_k = x1(t_{k-n_y})``. ``Cp``
    has two rows, ``y_k`` and the stage velocity ``x2(t_k)``.
    """
    phi, gam = zoh_plant(a, b, ts, lag_s, gain)
    nx, nu, ny = phi.shape[0], u_delay, y_delay
    n = nx + nu + ny
    ap, bp, cp = np.zeros((n, n)), np.zeros((n, 1)), np.zeros((2, n))
    ap[:nx, :nx] = phi
    if nu:
        ap[:nx, nx + nu - 1 : nx + nu] = gam  # the plant gets the oldest u
        bp[nx, 0] = 1.0
        for j in range(1, nu):
            ap[nx + j, nx + j - 1] = 1.0
    else:
        bp[:nx] = gam
    o = nx + nu
    if ny:
        ap[o, 0] = 1.0  # x1(t_k) enters the line
        for j in range(1, ny):
            ap[o + j, o + j - 1] = 1.0
        cp[0, o + ny - 1] = 1.0
    else:
        cp[0, 0] = 1.0
    cp[1, 1] = 1.0
    return ap, bp, cp


def _linear_map(step: Callable[[np.ndarray, np.ndarray], tuple], ns: int, ni: int) -> tuple:
    """``(A, B, C, D)`` of a linear ``step(s, inp) -> (out, s_next)`` by superposition."""
    a, b = np.zeros((ns, ns)), np.zeros((ns, ni))
    c, d = np.zeros((1, ns)), np.zeros((1, ni))
    for j in range(ns):
        e = np.zeros(ns)
        e[j] = 1.0
        out, nxt = step(e, np.zeros(ni))
        a[:, j], c[0, j] = nxt, out
    for j in range(ni):
        e = np.zeros(ni)
        e[j] = 1.0
        out, nxt = step(np.zeros(ns), e)
        b[:, j], d[0, j] = nxt, out
    return a, b, c, d


def controller_side(
    k_tilde: np.ndarray,
    dv: tuple[np.ndarray, ...],
    dob: tuple[np.ndarray, ...] | None,
    ts: float,
    *,
    snr: bool = False,
    v_true: bool = False,
) -> tuple[np.ndarray, ...]:
    """``(Ac, Bc, Cc, Dc)`` of the kernel's nominal controller, inputs ``[y_k, x2(t_k)]``.

    States ``[z_v (2), x_I, z_dob (n_d), u_{k-1}]``; ``dv`` and ``dob`` are the kernel's
    discrete filters ``(A, B, C, D)`` (:func:`npmdm_cli.study.packing.filters`), ``dob`` None
    without a DOB. Steps 2, 4, 6 and 7 of :mod:`npmdm_cli.engine.loop` with ``r = 0``,
    ``u_ad = 0`` and no saturation.
    """
    dva, dvb, dvc, dvd = dv
    nd = 0 if dob is None else dob[0].shape[0]
    ns = 2 + 1 + nd + 1
    k0, k1, k2 = (float(x) for x in k_tilde)

    def step(s: np.ndarray, inp: np.ndarray) -> tuple[float, np.ndarray]:
        zv, xi, zd, u_prev = s[:2], s[2], s[3 : 3 + nd], s[3 + nd]
        ym, vt = inp
        y = ym
        if dob is not None and snr:  # the controller gets y_hat (SNR-DOB)
            y = dob[2][1] @ zd + dob[3][1, 0] * ym + dob[3][1, 1] * u_prev
        v = vt if v_true else dvc[0] @ zv + dvd[0, 0] * y
        un = -(k0 * y + k1 * v + k2 * xi)
        udob, d_u = 0.0, 0.0
        if dob is not None:
            udob = dob[2][0] @ zd + dob[3][0, 0] * ym
            d_u = dob[3][0, 1]
        u = (un - udob) / (1.0 + d_u)
        nxt = np.zeros(ns)
        nxt[:2] = dva @ zv + dvb[:, 0] * y
        nxt[2] = xi - ts * y
        if dob is not None:
            nxt[3 : 3 + nd] = dob[0] @ zd + dob[1][:, 0] * ym + dob[1][:, 1] * u
        nxt[3 + nd] = u
        return u, nxt

    return _linear_map(step, ns, 2)


def loop_of(scenario, ctrl=None, *, lag_s: float | None = None) -> SampledLoop:
    """The sampled loop of a validated :class:`~npmdm_cli.config.schema.ExperimentConfig`.

    ``k~`` of its design (with the preset's ``integral_gain_scale`` when ``ctrl`` is given,
    as the kernel gets it), ``A, B`` of its simulated plant, its delays, differentiator and
    DOB (P_n of ``dob.nominal``); the actuator lag ``lag_s`` (default: the plant's own
    ``plant.actuator.time_constant_s``) with the plant's ``actuator.gain_scale``. A second
    mass, a position force or an observer, which the loop does not model, is a
    ConfigError (one line).
    """
    beyond = [what for what, there in (
        ("a second mass (plant.two_mass)", scenario.plant.two_mass is not None),
        ("the position force (plant.position_force_N_per_m_k)",
         any(a != 0 for a in scenario.plant.position_force_N_per_m_k or ())),
        ("the observer of Ch. 6", ctrl is not None and ctrl.observer_settings() is not None),
    ) if there]  # fmt: skip
    if beyond:
        raise ConfigError(
            [f"constraints.margins: loop: kernel: {beyond[0]} is not in the sampled loop "
             "(use loop: state_feedback)"]
        )  # fmt: skip
    design = make_design(scenario)
    k = design.k_tilde if ctrl is None else nominal_inputs(scenario, ctrl, design).k_tilde
    plant = scenario.plant
    a, b, _, _ = state_space(plant.resolved())
    lag = plant.actuator.time_constant_s if lag_s is None else lag_s
    ts = scenario.sample_time_s
    ap, bp, cp = plant_side(
        a, b, ts, lag_s=lag, gain=plant.actuator.gain_scale,
        u_delay=plant.input_delay_samples, y_delay=scenario.sensor.delay_samples,
    )  # fmt: skip
    flt = filters(scenario)
    dob = tuple(flt.dob) if scenario.dob.kind in DOB_IN_LOOP else None
    ac, bc, cc, dc = controller_side(
        k, tuple(flt.dv), dob, ts, snr=scenario.dob.kind == "snr",
        v_true=scenario.estimator.velocity == "true",
    )  # fmt: skip
    return SampledLoop(ap, bp, cp, ac, bc, cc, dc, ts)


__all__ = ["DOB_IN_LOOP", "SampledLoop", "controller_side", "loop_of", "plant_side", "zoh_plant"]
