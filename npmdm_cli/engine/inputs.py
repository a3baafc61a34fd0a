"""The kernel's inputs as named, typed structures (numba compiles NamedTuples and records).

One run is an :class:`Inputs`: a per-run record of scalars and flags (:data:`RUN_DTYPE`)
and NamedTuples of arrays for the plant, the signals, the filters, the nominal loop, the
reference model and the adaptive law. :func:`npmdm_cli.engine.batch.simulate_batch` takes
the same structures with a leading run axis (signals and regressors zero-padded; the
record's ``n_steps`` and ``n_features`` say how much of each row is used).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from npmdm_cli.control.laws import LAW_PARAM_FIELDS
from npmdm_cli.engine.codes import N_TRACE

#: Per-run scalars: fixed fields, then every law's own parameters (``KERNEL_PARAMS``).
_RUN_FIELDS: tuple[tuple[str, str], ...] = (
    ("ts", "f8"),  # controller sample time [s]
    ("substeps", "i8"),  # RK4 substeps per sample
    ("n_steps", "i8"),  # samples (the used length of the signals)
    ("n_features", "i8"),  # regressor entries (the used length of the law's arrays)
    ("law", "i8"),  # law code (control.laws.LAWS)
    ("dob", "i8"),  # DOB code (control.dob.DOB_KINDS)
    ("sign", "i8"),  # sign mode of the friction features (models.friction.SIGN_*)
    ("k_p", "f8"),  # Eq. (24): the reference gain without feed-forward (Eq. 12)
    ("feedforward", "?"),  # Eq. (31) if true, Eq. (12) if false
    ("ff_filter", "?"),  # r_dot, r_ddot from the differentiator (else analytic)
    ("e_true", "?"),  # e_out = r - x1 with the true x1 (else the measured y)
    ("v_true", "?"),  # the controller gets the true x2 (else Eq. 4)
    ("quantisation", "f8"),  # sensor resolution [m], 0 = none
    ("x_bound", "f8"),  # |x1| beyond this ends the run (STATUS_BOUND)
    ("v_s", "f8"),  # Stribeck velocity of the features beta4, beta5 (Eq. 46-47)
    ("delta", "f8"),  # Stribeck shape factor of the features
    ("k_atg", "f8"),  # atan sign steepness of the features
    ("u_delay", "i8"),  # samples between the computed u and the actuator
    ("y_delay", "i8"),  # samples between the stage position and its reading
    ("plant_ext", "?"),  # the extended plant (models.extended_plant) instead of Eq. (1)-(3)
    ("periodic_amp", "f8"),  # interferometer periodic error amplitude [m], 0 = none
    ("periodic_period", "f8"),  # its period in the true position [m]
    ("periodic_phase", "f8"),  # its phase [rad]
    ("observer", "i8"),  # control.observer.OBSERVER_KINDS code (0 = Eq. 4 + x_m)
    ("win_k0", "i8"),  # first sample of the metrics window (the saturation count's)
    ("win_k1", "i8"),  # one past its last sample
    ("anti_windup", "i8"),  # control.anti_windup.ANTI_WINDUP_KINDS code (0 = none)
    ("aw_gain", "f8"),  # its back-calculation gain
)
RUN_DTYPE = np.dtype(list(_RUN_FIELDS + LAW_PARAM_FIELDS), align=True)


class Plant(NamedTuple):
    """The simulated plant, Eq. (1)-(3)."""

    pp: np.ndarray  # (13,) parameters, layout models.plant_setup.P_*
    x0: np.ndarray  # (2,) initial state
    u_lim: np.ndarray  # (2,) saturation (u_min, u_max)
    pe: np.ndarray  # (N_EXT_PARAMS,) machine extensions, layout models.extended_plant.E_*


class Signals(NamedTuple):
    """Per-sample inputs, each ``(n,)``."""

    r: np.ndarray  # reference [m]
    rd: np.ndarray  # analytic r_dot
    rdd: np.ndarray  # analytic r_ddot
    noise: np.ndarray  # additive sensor noise [m]


class Filter(NamedTuple):
    """A discrete state-space filter ``z+ = A z + B w``, ``y = C z + D w``."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray


class Filters(NamedTuple):
    """The differentiator of Eq. (4) (input ``y``; outputs ``[v, a]``) and the DOB.

    The DOB's inputs are ``[y, u]``; output 0 is ``u_dob`` (Eq. 32-34), output 1 (SNR-DOB
    only) the measurement ``y_hat`` the controller gets instead of ``y``. ``dob_rest`` is
    its states at rest per unit ``[y, u]``, ``(I - A)^-1 B`` (``control.dob.rest_gains``).
    """

    dv: Filter
    dob: Filter
    dob_rest: np.ndarray  # (nzd, 2)


class Nominal(NamedTuple):
    """The PI-SFC with feed-forward (Eq. 17, 31)."""

    k_tilde: np.ndarray  # (3,) Eq. (17)
    kf_tilde: np.ndarray  # (3,) Eq. (31)


class ReferenceModel(NamedTuple):
    """``x_m+ = Ad x_m + Bd [r, r_dot, r_ddot]`` (Eq. 41/66) and ``P B~`` of ``s`` (Eq. 62)."""

    am_d: np.ndarray  # (3, 3)
    bm_d: np.ndarray  # (3, 3)
    pb: np.ndarray  # (3,)


class Law(NamedTuple):
    """The adaptive law's arrays, each ``(nf,)``; its code and scalars are in the record."""

    features: np.ndarray  # int64 feature codes (control.features.FEATURES)
    gain: np.ndarray  # Gamma or K diagonal
    omega: np.ndarray  # Omega_1 / Xi diagonal (derivative-free law)
    w0: np.ndarray  # initial weights


class Observer(NamedTuple):
    """The observer-based reference model's discrete matrices (:mod:`npmdm_cli.control.observer`).

    ``x^[k+1] = ad x^[k] + br [r, r_dot, r_ddot][k] + by [y, x_I][k]``; read only when the
    record's ``observer`` is not 0 (zeros otherwise).
    """

    ad: np.ndarray  # (3, 3)
    br: np.ndarray  # (3, 3)
    by: np.ndarray  # (3, 2)


class Scenario(NamedTuple):
    """Scheduled plant changes, each ``(ne,)``, and the sensor's dropout mask ``(n,)`` or ``(0,)``.

    Built by :func:`npmdm_cli.study.scenario.scenario_inputs`, applied by
    :mod:`npmdm_cli.engine.scenario`.

    Event ``i`` sets ``pp[idx]`` (``vec`` 0) or ``pe[idx]`` (``vec`` 1) from sample ``k0`` on:
    ``v0 + (v1 - v0) (k - k0) / n_ramp`` up to ``k0 + n_ramp``, then ``v1`` (a step for
    ``n_ramp = 0``). ``hold[k] != 0``: the sensor repeats its last reading.
    """

    vec: np.ndarray  # int64
    idx: np.ndarray  # int64
    k0: np.ndarray  # int64
    n_ramp: np.ndarray  # int64
    v0: np.ndarray
    v1: np.ndarray
    hold: np.ndarray  # uint8


def no_scenario() -> Scenario:
    """No events, no dropout (the nominal run)."""
    ints = np.zeros(0, dtype=np.int64)
    return Scenario(ints, ints, ints, ints, np.zeros(0), np.zeros(0), np.zeros(0, np.uint8))


class Inputs(NamedTuple):
    """Everything one kernel call reads (a run axis in front for the batch)."""

    run: np.void  # a record of RUN_DTYPE (an array of them for the batch)
    plant: Plant
    signals: Signals
    filters: Filters
    nominal: Nominal
    model: ReferenceModel
    law: Law
    observer: Observer
    scenario: Scenario = no_scenario()


class Outputs(NamedTuple):
    """What the kernel writes: the error per sample, two run statistics and, optionally, traces.

    ``n_sat`` and ``w_sq_max`` are accumulated (added to, maxed with), so that the chunks of
    a streamed run share one pair: they start at 0 for a new run.
    """

    e: np.ndarray  # (n,) error r - x1 [m]
    trace: np.ndarray  # (n_rec, N_TRACE), columns engine.codes.TRACE_COLUMNS
    w_trace: np.ndarray  # (n_rec, nf)
    phi_trace: np.ndarray  # (n_rec, nf)
    n_sat: np.ndarray  # (1,) int64: samples of the record's window with u clipped
    w_sq_max: np.ndarray  # (1,) the largest |W|^2 of the weights u_ad used


def run_stats() -> tuple[np.ndarray, np.ndarray]:
    """A new run's ``(n_sat, w_sq_max)`` of :class:`Outputs`, both zero."""
    return np.zeros(1, dtype=np.int64), np.zeros(1)


class State(NamedTuple):
    """The loop's state between two calls of :func:`npmdm_cli.engine.loop.advance`.

    A long run is simulated in chunks of samples (constant memory); everything the loop
    carries from one sample to the next is here, so chunk after chunk gives the samples of
    one call, bit for bit. Built by :func:`npmdm_cli.engine.start.initial_state`.
    """

    x: np.ndarray  # (N_EXT_STATE,) plant state [x1, v1, z, i, x2, v2]
    zv: np.ndarray  # (2,) differentiator of y (Eq. 4)
    zr: np.ndarray  # (2,) the same filter on r (``ff_filter``)
    zd: np.ndarray  # (nzd,) DOB states (Eq. 32-34)
    xm: np.ndarray  # (3,) reference model x_m, or the observer's x^
    w: np.ndarray  # (nf,) adaptive weights
    hist: np.ndarray  # (tau, nf) ring buffer W(t - tau) of the derivative-free law
    ubuf: np.ndarray  # actuator delay line
    ybuf: np.ndarray  # sensor delay line
    pp: np.ndarray  # the plant's parameters as the scenario left them
    pe: np.ndarray  # the extensions' parameters as the scenario left them
    scalars: np.ndarray  # (3,) float: x_I, the previous u, the sensor's last reading
    counts: np.ndarray  # (2,) int64: samples done (the next sample's k), trace rows written
    # work arrays, written before they are read in every sample (allocated once per run)
    phi: np.ndarray  # (nf,) the regressor phi
    scratch: np.ndarray  # (nf,) the projection law's update
    zd_old: np.ndarray  # (nzd,) the DOB states of the sample before


def run_record(base: np.void | None = None, **fields: float | int | bool) -> np.void:
    """A new :data:`RUN_DTYPE` record: a copy of ``base`` (or zeros) with ``fields`` set.

    Always a copy: ``np.array(record)`` would share the record's memory. Unknown field
    names are errors.
    """
    rec = np.zeros((), dtype=RUN_DTYPE)
    if base is not None:
        rec[()] = base
    for name, value in fields.items():
        rec[name] = value
    return rec[()]


def outputs(n: int, nf: int, trace_every: int = 0) -> Outputs:
    """Output arrays for ``n`` samples: ``e`` NaN, traces for every ``trace_every``-th."""
    n_rec = (n + trace_every - 1) // trace_every if trace_every > 0 else 0
    return Outputs(
        e=np.full(n, np.nan),
        trace=np.zeros((n_rec, N_TRACE)),
        w_trace=np.zeros((n_rec, nf)),
        phi_trace=np.zeros((n_rec, nf)),
        n_sat=np.zeros(1, dtype=np.int64),
        w_sq_max=np.zeros(1),
    )
