"""The configuration of one run packed into the kernel's typed inputs.

Each function below builds one field of :class:`npmdm_cli.engine.inputs.Inputs` from the
resolved experiment and controller configuration: the per-run record (:func:`run_record`),
the true plant (Eq. 1-3, :func:`plant_inputs`), the reference and noise signals
(:func:`signals`), the differentiator of Eq. (4) and the DOB of Eq. (32) (:func:`filters`),
the nominal loop of Eq. (17) and (31) (:func:`nominal_inputs`), the reference model of
Eq. (41) and (66) (:func:`reference_model`), the adaptive law (:func:`law_inputs`) and the
observer (:func:`observer_inputs`). :func:`npmdm_cli.study.simulation.prepare` assembles them.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from npmdm_cli.config.references import reference_speed
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.anti_windup import ANTI_WINDUP_KINDS
from npmdm_cli.control.design import Design
from npmdm_cli.control.dob import DOB_KINDS, dob_filter, rest_gains
from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws import LAWS, ControllerConfig
from npmdm_cli.control.laws.options import (
    resolved_anti_windup,
    resolved_feedforward_offset,
    resolved_law_defaults,
)
from npmdm_cli.control.observer import OBSERVER_KINDS, ObserverDesign
from npmdm_cli.engine import inputs as I
from npmdm_cli.models.estimators import differentiator_ss, discretise, tau_from_cutoff_hz
from npmdm_cli.models.extended_plant import pack_extensions
from npmdm_cli.models.friction import sign_code
from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant_setup import pack, required_substeps, state_space
from npmdm_cli.models.references.periodic import UnitSine, constant, scaled_sine, sine, unit_sine
from npmdm_cli.models.references.segments import velocity_segments
from npmdm_cli.models.references.steps import multi_step
from npmdm_cli.models.sensor import ar1_coefficient, gauss_markov_noise
from npmdm_cli.study.scenario import scenario_states
from npmdm_cli.util.memo import Memo, json_key

__all__ = [
    "SignalChunks",
    "filters",
    "law_inputs",
    "nominal_inputs",
    "observer_code",
    "observer_inputs",
    "plant_inputs",
    "reference_model",
    "reference_signals",
    "run_record",
    "sampled_reference_model",
    "signals",
    "substeps_for",
    "window_slice",
]


def reference_signals(cfg: ExperimentConfig, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """``r, r_dot, r_ddot`` at the sample times ``t`` (analytic)."""
    ref = cfg.reference
    if ref.kind == "sine":
        return sine(t, ref.amplitude_m, ref.frequency_hz, ref.phase_rad, ref.offset_m)
    if ref.kind == "constant":
        return constant(t, ref.value_m)
    if ref.kind == "velocity_segments":
        return velocity_segments(
            t, ref.v_min_m_s, ref.v_max_m_s, ref.n_levels, ref.dwell_s, ref.stroke_m,
            ref.a_max_m_s2, ref.j_max_m_s3, ref.rest_s, ref.start_s, ref.initial_m,
        )  # fmt: skip
    return multi_step(t, ref.spec())  # the limits of models.references.kinds.StepLimitLaw


def substeps_for(cfg: ExperimentConfig, true: PlantParameters | None = None) -> int:
    """RK4 substeps per sample: the config's, or the stability bound for ``auto``.

    With a machine extension on, the bound of the extended plant
    (:func:`npmdm_cli.models.extended_plant.extended_substeps`). ``true``: ``cfg.plant.resolved()``
    if the caller has it already.
    """
    if cfg.plant.substeps != "auto":
        return int(cfg.plant.substeps)
    if cfg.scenario is not None:  # the stiffest plant the schedule reaches
        return max(substeps_for(c) for c in scenario_states(cfg))
    if cfg.plant.extended:
        return cfg.plant.extended_substeps(cfg.sample_time_s, reference_speed(cfg.reference))
    true = true if true is not None else cfg.plant.resolved()
    sign, k_atg, ts = sign_code(cfg.plant.sign), cfg.plant.k_atg, cfg.sample_time_s
    key = (json_key(true), sign, k_atg, ts)
    return _SUBSTEPS.get(key, lambda: required_substeps(true, sign, k_atg, ts))


def signals(cfg: ExperimentConfig, noise_seed: int) -> I.Signals:
    """Reference, its analytic derivatives and the sensor noise for every sample.

    The noise is white (Section 4.2), or first-order Gauss-Markov from the same draws with
    ``sensor.correlation_time_s > 0`` (:func:`npmdm_cli.models.sensor.gauss_markov_noise`).
    Both are memoized (:mod:`npmdm_cli.util.memo`) and shared by the runs that need the
    same (not copied: 1 MB each); the kernel only reads them (``tests/unit/study/test_memo``).
    """
    ts = cfg.sample_time_s
    n = int(round(cfg.duration_s / ts))
    ref_key = (json_key(cfg.reference), ts, n)
    ref = _REFERENCES.get(ref_key, lambda: _reference_arrays(cfg, ts, n))
    r, rd, rdd = ref
    std = cfg.sensor.noise_std_m
    tau_c = cfg.sensor.correlation_time_s
    noise_key = (noise_seed, n, std, ts, tau_c)
    noise = _NOISE.get(noise_key, lambda: _noise(noise_seed, n, std, ts, tau_c))
    return I.Signals(r=r, rd=rd, rdd=rdd, noise=noise)


#: Reference and noise arrays by their numeric inputs (a few MB each: few are kept).
_REFERENCES: Memo[tuple[np.ndarray, ...]] = Memo(4)
_NOISE: Memo[np.ndarray] = Memo(2)
_FILTERS: Memo[I.Filters] = Memo(16)
_SUBSTEPS: Memo[int] = Memo(16)
_REFERENCE_MODELS: Memo[tuple[np.ndarray, np.ndarray]] = Memo(16)


#: The amplitude-free sin/cos of the sine references, shared by a sweep over the amplitude.
_UNIT_SINES: Memo[UnitSine] = Memo(2)


def _reference_arrays(cfg: ExperimentConfig, ts: float, n: int) -> tuple[np.ndarray, ...]:
    ref = cfg.reference
    if ref.kind == "sine":  # sin and cos once per frequency, phase and length: same numbers
        f, phase = ref.frequency_hz, ref.phase_rad
        unit = _UNIT_SINES.get((f, phase, ts, n), lambda: unit_sine(np.arange(n) * ts, f, phase))
        profile = scaled_sine(unit, ref.amplitude_m, ref.offset_m)
    else:
        profile = reference_signals(cfg, np.arange(n) * ts)
    return tuple(np.ascontiguousarray(a, dtype=np.float64) for a in profile)


def _noise(seed: int, n: int, std: float, ts: float, tau_c: float) -> np.ndarray:
    if std > 0 and tau_c > 0:
        draws = np.random.default_rng(seed).standard_normal(n)
        return gauss_markov_noise(draws, std, ts, tau_c)
    if std > 0:
        return np.random.default_rng(seed).standard_normal(n) * std
    return np.zeros(n)


class SignalChunks:
    """The signals of :func:`signals`, consecutive chunks at a time, never the whole run.

    ``take(k1)`` returns samples ``next_k .. k1 - 1``: the reference at ``t = k Ts``
    computed for those samples only, and the noise drawn from one generator in order (a
    generator's draws in chunks are its draws at once) and, for Gauss-Markov noise,
    filtered with the filter's state carried over. Sample for sample the numbers of
    :func:`signals` (``tests/unit/study/test_streaming.py``), in memory of one chunk.
    """

    def __init__(self, cfg: ExperimentConfig, noise_seed: int) -> None:
        self.cfg = cfg
        self.ts = cfg.sample_time_s
        self.n = int(round(cfg.duration_s / self.ts))
        self.next_k = 0
        self._rng = np.random.default_rng(noise_seed)
        self._zi: np.ndarray | None = None  # the Gauss-Markov filter's state

    def take(self, k1: int) -> I.Signals:
        """Samples ``next_k`` to ``min(k1, n) - 1``; ``next_k`` moves on."""
        k0, k1 = self.next_k, min(int(k1), self.n)
        t = np.arange(k0, k1) * self.ts
        ref = self.cfg.reference
        if ref.kind == "sine":  # as _reference_arrays: unit sine, then scaled
            unit = unit_sine(t, ref.frequency_hz, ref.phase_rad)
            profile = scaled_sine(unit, ref.amplitude_m, ref.offset_m)
        else:
            profile = reference_signals(self.cfg, t)
        r, rd, rdd = (np.ascontiguousarray(a, dtype=np.float64) for a in profile)
        self.next_k = k1
        return I.Signals(r=r, rd=rd, rdd=rdd, noise=self._noise(k1 - k0))

    def _noise(self, m: int) -> np.ndarray:
        std = self.cfg.sensor.noise_std_m
        tau_c = self.cfg.sensor.correlation_time_s
        if std <= 0:
            return np.zeros(m)
        draws = self._rng.standard_normal(m)
        if tau_c <= 0:
            return draws * std
        from scipy.signal import lfilter  # as models.sensor (scipy.signal loads on use)

        a = ar1_coefficient(self.ts, tau_c)
        b0 = math.sqrt(1.0 - a * a) * std
        if self._zi is None:  # gauss_markov_noise's start: the first output is sigma w_0
            self._zi = np.array([(std - b0) * draws[0]]) if m else None
        if not m:
            return draws
        out, self._zi = lfilter([b0], [1.0, -a], draws, zi=self._zi)
        return np.ascontiguousarray(out)


def plant_inputs(cfg: ExperimentConfig, true: PlantParameters | None = None) -> I.Plant:
    """The true plant (Eq. 1-3) packed for the kernel, its initial state and saturation.

    ``pe`` carries the machine extensions (:func:`extended_plant.pack_extensions`); the
    kernel reads it only when the run record's ``plant_ext`` is set.
    """
    p = cfg.plant
    true = true if true is not None else p.resolved()
    return I.Plant(
        pp=pack(true, sign_code(p.sign), p.k_atg, p.external_force_N),
        x0=np.array(p.initial_state, dtype=np.float64),
        u_lim=np.array(p.saturation, dtype=np.float64),
        pe=pack_extensions(true, **p.extension_kwargs(true)),
    )


def _filter(f: object) -> I.Filter:
    return I.Filter(a=f.A, b=f.B, c=f.C, d=f.D)  # type: ignore[attr-defined]


def filters(cfg: ExperimentConfig, nominal: PlantParameters | None = None) -> I.Filters:
    """The differentiator of Eq. (4) (shared by ``y`` and, optionally, ``r``) and the DOB.

    The DOB's P_n (Eq. 32) is the design model unless ``dob.nominal`` changes it.
    Memoized on the estimator, the DOB and P_n; every run gets its own copies.
    """
    ts = cfg.sample_time_s
    est = cfg.estimator
    p_n = cfg.dob.nominal.resolve(nominal if nominal is not None else cfg.design.resolved())
    key = (json_key(est), cfg.dob.kind, cfg.dob.cutoff_rad_s, json_key(p_n), ts)

    def compute() -> I.Filters:
        dv = discretise(
            differentiator_ss(tau_from_cutoff_hz(est.cutoff_hz)), ts, est.discretisation
        )
        dob = dob_filter(cfg.dob.kind, p_n, cfg.dob.cutoff_rad_s, ts)
        return I.Filters(dv=_filter(dv), dob=_filter(dob), dob_rest=rest_gains(dob))

    f = _FILTERS.get(key, compute)
    return I.Filters(
        *(I.Filter(*(np.array(m, copy=True) for m in flt)) for flt in (f.dv, f.dob)),
        dob_rest=f.dob_rest.copy(),
    )


def reference_model(
    cfg: ExperimentConfig, design: Design, nominal: PlantParameters | None = None
) -> I.ReferenceModel:
    """``x_m' = A_m x_m + B [r, r_dot, r_ddot]`` (Eq. 66 with FF, Eq. 41 without), discrete."""
    ts = cfg.sample_time_s
    if cfg.design.reference_model == "sampled":
        nominal = nominal if nominal is not None else cfg.design.resolved()
        ff = cfg.feedforward
        key = (json_key(nominal), ts, ff, design.k_p, design.k_tilde.tobytes(),
               design.K_f_tilde.tobytes())  # fmt: skip
        am_d, bm_d = (
            np.array(m, copy=True)  # each run its own copy
            for m in _REFERENCE_MODELS.get(
                key, lambda: sampled_reference_model(design, nominal, ts, ff)
            )
        )
    else:
        if cfg.feedforward:
            b_in = design.B_mf.copy()
            b_in[:, 0] += design.R_tilde
        else:
            b_in = np.zeros((3, 3))
            b_in[:, 0] = design.B_m
        am_d, bm_d = _zoh(design.A_m, b_in, ts)
    return I.ReferenceModel(am_d=am_d, bm_d=bm_d, pb=design.PB.astype(np.float64))


def law_inputs(ctrl: ControllerConfig, defaults: dict | None = None) -> I.Law:
    """The adaptive law's arrays: feature codes, gains, ``Omega_1`` and initial weights.

    ``defaults`` (the config's ``controller_defaults``) may scale the preset's gains and
    give its initial weights (:class:`~npmdm_cli.control.laws.options.ControllerDefaults`);
    a controller's own ``initial_weights`` win.
    """
    _, feats, gains, omega = ctrl.law_features_gains()
    scale, w_default = resolved_law_defaults(ctrl.preset, defaults or {})
    w0 = ctrl.initial_weights if ctrl.initial_weights is not None else w_default
    if w0 is None:
        w0 = [0.0] * len(feats)
    elif len(w0) != len(feats):
        raise ValueError(
            f"controller_defaults.{ctrl.preset}.initial_weights: {len(w0)} values for "
            f"{len(feats)} features {list(feats)}"
        )
    return I.Law(
        features=np.array([FEATURES[f] for f in feats], dtype=np.int64),
        gain=np.array(gains, dtype=np.float64) * scale,
        omega=np.array(omega, dtype=np.float64),
        w0=np.array(w0, dtype=np.float64),
    )


def run_record(
    cfg: ExperimentConfig,
    ctrl: ControllerConfig,
    design: Design,
    n_steps: int,
    nominal: PlantParameters | None = None,
    true: PlantParameters | None = None,
) -> np.void:
    """The per-run scalars and flags (:data:`~npmdm_cli.engine.inputs.RUN_DTYPE`).

    ``win_k0, win_k1``: the samples of the metrics window (:func:`window_slice`), over which
    the kernel counts the saturated samples. ``anti_windup, aw_gain``: the controller's own
    ``anti_windup``, else its preset's ``controller_defaults`` one, else none (the thesis).

    ``nominal``, ``true``: ``cfg.design.resolved()``, ``cfg.plant.resolved()`` if known.
    """
    law, feats, _, _ = ctrl.law_features_gains()
    fr_nom = (nominal if nominal is not None else cfg.design.resolved()).friction
    win = window_slice(n_steps, cfg.sample_time_s, cfg.metrics.window_s)
    aw = resolved_anti_windup(ctrl.preset, ctrl.anti_windup, cfg.controller_defaults)
    return I.run_record(
        ts=cfg.sample_time_s,
        substeps=substeps_for(cfg, true),
        n_steps=n_steps,
        n_features=len(feats),
        law=LAWS[law],
        dob=DOB_KINDS[cfg.dob.kind],
        sign=sign_code(ctrl.sign or cfg.plant.sign),
        k_p=design.k_p,
        feedforward=cfg.feedforward,
        ff_filter=cfg.estimator.derivatives == "filter",
        e_true=cfg.metrics.position == "true",
        v_true=cfg.estimator.velocity == "true",
        quantisation=cfg.sensor.quantisation_m,
        x_bound=cfg.plant.position_bound_m,
        v_s=ctrl.stribeck_velocity_m_per_s or fr_nom.stribeck_velocity_m_per_s,
        delta=ctrl.shape_factor or fr_nom.shape_factor,
        k_atg=ctrl.k_atg or _default_k_atg(cfg, ctrl.preset) or cfg.plant.k_atg,
        u_delay=cfg.plant.input_delay_samples,
        y_delay=cfg.sensor.delay_samples,
        plant_ext=cfg.plant.extended,
        periodic_amp=cfg.sensor.periodic_error.amplitude_m,
        periodic_period=cfg.sensor.periodic_error.period_m,
        periodic_phase=cfg.sensor.periodic_error.phase_rad,
        observer=observer_code(ctrl),
        win_k0=win.start,
        win_k1=win.stop,
        anti_windup=ANTI_WINDUP_KINDS[aw.kind],
        aw_gain=aw.gain,
        **ctrl.kernel_params(),
    )


def window_slice(n: int, ts: float, window: tuple[float, float | None]) -> slice:
    """Samples of the metrics window ``[t0, t1)`` of a run of ``n`` samples."""
    t0, t1 = window
    i0 = min(n, int(np.ceil(t0 / ts - 1e-9)))
    i1 = n if t1 is None else min(n, int(np.ceil(t1 / ts - 1e-9)))
    return slice(i0, i1)


def _default_k_atg(cfg: ExperimentConfig, preset: str) -> float | None:
    entry = cfg.controller_defaults.get(preset)
    return entry.k_atg if entry is not None else None


def nominal_inputs(cfg: ExperimentConfig, ctrl: ControllerConfig, design: Design) -> I.Nominal:
    """``K~`` (Eq. 17) and ``K~_f`` (Eq. 31) of the control law.

    A ``feedforward_offset`` (the controller's own, else ``controller_defaults`` of its
    preset) is added to ``K~_f`` here only; the reference model keeps the design's ``B_mf``
    (the implementation-mismatch hypothesis of ``control.laws.options.ControllerExtensions``).
    ``controller_defaults.<preset>.feedforward: false`` replaces ``K~_f`` by Eq. (12)'s
    ``[k_p, 0, 0]`` and ``integral_gain_scale`` scales ``k~_I``, also here only
    (``control.laws.options.ControllerDefaults``).
    """
    kf = design.K_f_tilde.astype(np.float64)
    k = design.k_tilde.astype(np.float64)
    entry = cfg.controller_defaults.get(ctrl.preset)
    if entry is not None and entry.feedforward is False:  # Eq. (12): u_n = -K~ x~ + k_p r
        kf = np.array([design.k_p, 0.0, 0.0], dtype=np.float64)
    offset = resolved_feedforward_offset(
        ctrl.preset, ctrl.feedforward_offset, cfg.controller_defaults
    )
    if offset is not None:
        kf = kf + np.array(offset, dtype=np.float64)
    if entry is not None and entry.integral_gain_scale is not None:
        k[2] *= entry.integral_gain_scale
    return I.Nominal(k_tilde=k, kf_tilde=kf)


def observer_code(ctrl: ControllerConfig) -> int:
    """The run record's ``observer`` code (``control.observer.OBSERVER_KINDS``)."""
    obs = ctrl.observer_settings()
    return OBSERVER_KINDS[obs.feedback] if obs is not None else OBSERVER_KINDS["none"]


def observer_inputs(od: ObserverDesign | None) -> I.Observer:
    """The observer's discrete matrices for the kernel; zeros when off."""
    if od is None:
        return I.Observer(ad=np.zeros((3, 3)), br=np.zeros((3, 3)), by=np.zeros((3, 2)))
    return I.Observer(ad=od.ad, br=od.br, by=od.by)


def sampled_reference_model(
    design: Design, nominal: PlantParameters, ts: float, feedforward: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Reference model (Eq. 41/66) as the nominal loop under the kernel's sampled control.

    ``x_m[k+1] = Am_d x_m[k] + Bm_d [r, r_dot, r_ddot][k]`` for the nominal plant with ``u``
    held over each sample (ZOH) and ``x_I`` integrated by forward Euler, exactly as the
    kernel controls the real plant. Discretising the continuous ``A_m`` instead leaves a
    half-sample lag ``~ r_dot Ts / 2`` in ``e = x~ - x_m`` even under perfect compensation,
    which the adaptive laws then learn (it biased the weights by O(1) in the Lyapunov test).
    """
    a, b, _, _ = state_space(nominal)
    blk = np.zeros((3, 3))
    blk[:2, :2] = a
    blk[:2, 2:] = b
    e = expm(blk * ts)
    phi, gam = e[:2, :2], e[:2, 2]
    k = design.k_tilde
    kf = design.K_f_tilde if feedforward else np.array([design.k_p, 0.0, 0.0])
    am = np.zeros((3, 3))
    bm = np.zeros((3, 3))
    am[:2, :2] = phi - np.outer(gam, k[:2])
    am[:2, 2] = -gam * k[2]
    am[2] = [-ts, 0.0, 1.0]
    bm[:2] = np.outer(gam, kf)
    bm[2, 0] = ts
    return np.ascontiguousarray(am), np.ascontiguousarray(bm)


def _zoh(a: np.ndarray, b: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact ZOH discretisation via the block matrix exponential."""
    n, m = a.shape[0], b.shape[1]
    blk = np.zeros((n + m, n + m))
    blk[:n, :n] = a
    blk[:n, n:] = b
    e = expm(blk * ts)
    return np.ascontiguousarray(e[:n, :n]), np.ascontiguousarray(e[:n, n:])
