"""From one resolved run (a scenario and one controller) to the kernel's arrays and back.

:func:`prepare` turns the configuration into plain numeric arrays (the design, the
discretised filters, the reference and the noise); :func:`run` calls the compiled kernel
and returns the error signal, the final weights and, on request, the traces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from npmdm_cli.config.schema import ControllerConfig, ExperimentConfig
from npmdm_cli.control.design import Design, design_controller
from npmdm_cli.control.presets import FEATURES, LAWS
from npmdm_cli.engine import loop as K
from npmdm_cli.models import references as refs
from npmdm_cli.models.estimators import (
    classical_dob_ss,
    differentiator_ss,
    discretise,
    discretise_snr_dob,
    snr_dob_ss,
    tau_from_cutoff_hz,
)
from npmdm_cli.models.friction import sign_code, stribeck_force_array
from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant import (
    P_DELTA,
    P_FC,
    P_FS,
    P_KATG,
    P_SIGMA,
    P_SIGN,
    P_VS,
    pack,
    required_substeps,
    state_space,
)

STATUS_REASONS = {
    K.STATUS_OK: "",
    K.STATUS_NONFINITE: "diverged: non-finite state",
    K.STATUS_BOUND: "diverged: |x1| beyond plant.position_bound_m",
}


def make_design(cfg: ExperimentConfig) -> Design:
    """The design of Section 1.4.4 for this config's design model and weights."""
    d = cfg.design
    return design_controller(
        d.resolved(), np.array(d.q_lqr), d.r_lqr, np.diag(np.array(d.lyapunov_q))
    )


def reference_signals(cfg: ExperimentConfig, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """``r, r_dot, r_ddot`` at the sample times ``t`` (analytic)."""
    ref = cfg.reference
    if ref.kind == "sine":
        return refs.sine(t, ref.amplitude_m, ref.frequency_hz, ref.phase_rad, ref.offset_m)
    if ref.kind == "constant":
        return refs.constant(t, ref.value_m)
    if ref.kind == "velocity_segments":
        return refs.velocity_segments(
            t, ref.v_min_m_s, ref.v_max_m_s, ref.n_levels, ref.dwell_s, ref.stroke_m,
            ref.a_max_m_s2, ref.j_max_m_s3, ref.rest_s, ref.start_s, ref.initial_m,
        )  # fmt: skip
    if ref.limits == "scaled":
        a_def, j_def = refs.scaled_limits(ref.v_max_m_s)
    else:
        a_def, j_def = refs.DEFAULT_A_MAX_M_S2, refs.DEFAULT_J_MAX_M_S3
    a_max = ref.a_max_m_s2 if ref.a_max_m_s2 is not None else a_def
    j_max = ref.j_max_m_s3 if ref.j_max_m_s3 is not None else j_def
    if ref.kind == "multi_step":
        return refs.multi_step(
            t, ref.waypoints_m, ref.dwell_s, ref.v_max_m_s, a_max, j_max, ref.start_s, ref.initial_m
        )
    return refs.double_step(t, ref.height_m, ref.dwell_s, ref.v_max_m_s, a_max, j_max, ref.start_s)


@dataclass
class KernelInputs:
    """Everything :func:`kernel.simulate` needs, as numpy arrays and scalars."""

    args: dict[str, object]
    n_steps: int
    n_features: int
    substeps: int
    design: Design
    true_plant: PlantParameters
    nominal: PlantParameters
    feature_names: tuple[str, ...] = ()


def prepare(
    cfg: ExperimentConfig,
    ctrl: ControllerConfig,
    noise_seed: int,
    design: Design | None = None,
) -> KernelInputs:
    """Build the kernel's arguments for ``cfg`` with controller ``ctrl``."""
    design = design if design is not None else make_design(cfg)
    ts = cfg.sample_time_s
    n = int(round(cfg.duration_s / ts))
    t = np.arange(n) * ts
    r, rd, rdd = (np.ascontiguousarray(a, dtype=np.float64) for a in reference_signals(cfg, t))
    rng = np.random.default_rng(noise_seed)
    std = cfg.sensor.noise_std_m
    noise = rng.standard_normal(n) * std if std > 0 else np.zeros(n)
    plant = cfg.plant.resolved()
    psign = sign_code(cfg.plant.sign)
    substeps = (
        required_substeps(plant, psign, cfg.plant.k_atg, ts)
        if cfg.plant.substeps == "auto"
        else int(cfg.plant.substeps)
    )
    # differentiator (Eq. 4), shared by y and (optionally) r
    dv = discretise(
        differentiator_ss(tau_from_cutoff_hz(cfg.estimator.cutoff_hz)),
        ts,
        cfg.estimator.discretisation,
    )
    nominal = cfg.design.resolved()
    if cfg.dob.kind == "classical":
        dob = discretise(classical_dob_ss(nominal, cfg.dob.cutoff_rad_s), ts, "bilinear")
    elif cfg.dob.kind == "snr":  # 10 states, outputs [u_dob, y_hat]: y_hat feeds the controller
        dob = discretise_snr_dob(snr_dob_ss(nominal, cfg.dob.cutoff_rad_s), ts)
    else:
        dob = discretise(
            classical_dob_ss(nominal, 1000.0), ts, "bilinear"
        )  # unused placeholder shapes
    # reference model x_m' = A_m x_m + B [r, r_dot, r_ddot] (Eq. 66 with FF, Eq. 41 without)
    if cfg.feedforward:
        b_in = design.B_mf.copy()
        b_in[:, 0] += design.R_tilde
    else:
        b_in = np.zeros((3, 3))
        b_in[:, 0] = design.B_m
    if cfg.design.reference_model == "sampled":
        am_d, bm_d = sampled_reference_model(design, nominal, ts, cfg.feedforward)
    else:
        am_d, bm_d = _zoh(design.A_m, b_in, ts)
    law, feats, gains, omega = ctrl.law_features_gains()
    nf = len(feats)
    fr_nom = nominal.friction
    cp = np.zeros(K.N_CTRL_PARAMS)
    cp[K.C_KP] = design.k_p
    cp[K.C_FF] = 1.0 if cfg.feedforward else 0.0
    cp[K.C_FF_FILTER] = 1.0 if cfg.estimator.derivatives == "filter" else 0.0
    cp[K.C_DOB] = {"none": 0.0, "classical": 1.0, "snr": 2.0}[cfg.dob.kind]
    cp[K.C_Q] = cfg.sensor.quantisation_m
    cp[K.C_XBOUND] = cfg.plant.position_bound_m
    cp[K.C_VS] = ctrl.stribeck_velocity_m_per_s or fr_nom.stribeck_velocity_m_per_s
    cp[K.C_DELTA] = ctrl.shape_factor or fr_nom.shape_factor
    cp[K.C_KATG] = ctrl.k_atg or cfg.plant.k_atg
    cp[K.C_SIGN] = float(sign_code(ctrl.sign or cfg.plant.sign))
    cp[K.C_LAW_SIGMA] = ctrl.sigma
    cp[K.C_LAW_MU] = ctrl.mu
    cp[K.C_LAW_WMAX] = ctrl.w_max
    cp[K.C_LAW_EPS] = ctrl.epsilon
    cp[K.C_E_TRUE] = 1.0 if cfg.metrics.position == "true" else 0.0
    cp[K.C_V_TRUE] = 1.0 if cfg.estimator.velocity == "true" else 0.0
    cp[K.C_UDELAY] = float(cfg.plant.input_delay_samples)
    cp[K.C_YDELAY] = float(cfg.sensor.delay_samples)
    w0 = np.array(ctrl.initial_weights if ctrl.initial_weights is not None else [0.0] * nf, float)
    args = dict(
        pp=pack(plant, psign, cfg.plant.k_atg, cfg.plant.external_force_N),
        x0=np.array(cfg.plant.initial_state, dtype=np.float64),
        u_lim=np.array(cfg.plant.saturation, dtype=np.float64),
        substeps=substeps,
        ts=ts,
        r=r,
        rd=rd,
        rdd=rdd,
        noise=noise,
        cp=cp,
        k_tilde=design.k_tilde.astype(np.float64),
        kf_tilde=design.K_f_tilde.astype(np.float64),
        dv_a=dv.A,
        dv_b=dv.B,
        dv_c=dv.C,
        dv_d=dv.D,
        dob_a=dob.A,
        dob_b=dob.B,
        dob_c=dob.C,
        dob_d=dob.D,
        am_d=am_d,
        bm_d=bm_d,
        pb=design.PB.astype(np.float64),
        features=np.array([FEATURES[f] for f in feats], dtype=np.int64),
        law=LAWS[law],
        gain=np.array(gains, dtype=np.float64),
        omega=np.array(omega, dtype=np.float64),
        delay=int(ctrl.delay_samples),
        w0=w0,
    )
    return KernelInputs(
        args=args,
        n_steps=n,
        n_features=nf,
        substeps=substeps,
        design=design,
        true_plant=plant,
        nominal=nominal,
        feature_names=tuple(feats),
    )


def ideal_matched_uncertainty(
    x1: np.ndarray,
    x2: np.ndarray,
    u_n: np.ndarray,
    true: PlantParameters,
    nominal: PlantParameters,
    pp: np.ndarray,
) -> np.ndarray:
    """The ``u_ad`` that would make the true plant follow the nominal one (Figures 14, 20, 26).

    With ``x2' = b u + f(x)`` for the true plant and ``b_n u + f_n(x)`` for the nominal one,
    ``lambda = b / b_n`` and ``W_s^T beta_s = (f - f_n) / b_n`` (Eq. 39, 45), the ideal term is
    ``W^T beta~ = (1 - 1/lambda) u_n + W_s^T beta_s / lambda`` (Eq. 75-77); for a known input
    matrix (lambda = 1) it is Eq. (45). Evaluated on the true states ``x1, x2``.
    """
    from npmdm_cli.models.plant import P_FORCE

    fr = stribeck_force_array(
        np.ascontiguousarray(x2),
        pp[P_FC],
        pp[P_FS],
        pp[P_SIGMA],
        pp[P_VS],
        pp[P_DELTA],
        int(pp[P_SIGN]),
        pp[P_KATG],
    )
    m, mn = true.mass_kg, nominal.mass_kg
    f_true = (-true.stiffness_N_per_m * x1 - true.damping_N_s_per_m * x2 - fr + pp[P_FORCE]) / m
    f_nom = (-nominal.stiffness_N_per_m * x1 - nominal.damping_N_s_per_m * x2) / mn
    lam = true.input_gain / nominal.input_gain
    ws_beta = (f_true - f_nom) / nominal.input_gain
    return (1.0 - 1.0 / lam) * u_n + ws_beta / lam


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


@dataclass
class RunOutput:
    """What one kernel call returns, in numpy form."""

    status: int
    reason: str
    samples_done: int
    e: np.ndarray  # error r - x1 per sample [m] (NaN after a divergence)
    w_final: np.ndarray
    substeps: int
    traces: dict[str, np.ndarray] = field(default_factory=dict)


def run(inputs: KernelInputs, trace_every: int = 0) -> RunOutput:
    """Run the kernel once; ``trace_every > 0`` keeps every n-th sample of the signals."""
    n, nf = inputs.n_steps, inputs.n_features
    e = np.full(n, np.nan)
    n_rec = (n + trace_every - 1) // trace_every if trace_every > 0 else 0
    trace = np.zeros((n_rec, K.N_TRACE))
    w_trace = np.zeros((n_rec, nf))
    phi_trace = np.zeros((n_rec, nf))
    status, done, w = K.simulate(
        **inputs.args,
        e_out=e,
        trace_every=trace_every,
        trace=trace,
        w_trace=w_trace,
        phi_trace=phi_trace,
    )
    traces: dict[str, np.ndarray] = {}
    if trace_every > 0:
        n_kept = (done + trace_every - 1) // trace_every
        traces = {name: trace[:n_kept, i] for i, name in enumerate(K.TRACE_COLUMNS)}
        traces["W"] = w_trace[:n_kept]
        traces["phi"] = phi_trace[:n_kept]
        traces["u_ad_terms"] = traces["W"] * traces["phi"]  # Eq. (186)
        traces["delta_ideal"] = ideal_matched_uncertainty(
            traces["x1"],
            traces["x2"],
            traces["u_n"],
            inputs.true_plant,
            inputs.nominal,
            inputs.args["pp"],
        )
        traces["features"] = np.array(inputs.feature_names, dtype=str)
    if status != K.STATUS_OK:
        e[done:] = np.nan
    return RunOutput(
        status=int(status),
        reason=STATUS_REASONS[int(status)],
        samples_done=int(done),
        e=e,
        w_final=np.asarray(w),
        substeps=inputs.substeps,
        traces=traces,
    )


def batch_args(inputs: list[KernelInputs]) -> dict[str, object]:
    """Stack prepared runs into the arguments of :func:`kernel.simulate_batch`.

    Signals are padded to the longest run, regressors to the largest feature count; the
    error output ``e_out`` (runs x samples) starts as NaN. All runs must share the filter
    shapes (the DOB kind).
    """
    n_max = max(i.n_steps for i in inputs)
    nf_max = max(i.n_features for i in inputs)
    nrun = len(inputs)

    def stack(key: str, dtype: object = np.float64) -> np.ndarray:
        return np.ascontiguousarray(np.stack([np.asarray(i.args[key], dtype) for i in inputs]))

    def pad(key: str, width: int, dtype: object = np.float64) -> np.ndarray:
        out = np.zeros((nrun, width), dtype)
        for j, i in enumerate(inputs):
            v = np.asarray(i.args[key], dtype)
            out[j, : v.shape[0]] = v
        return out

    keys = ("pp", "x0", "u_lim", "cp", "k_tilde", "kf_tilde", "dv_a", "dv_b", "dv_c", "dv_d")
    keys += ("dob_a", "dob_b", "dob_c", "dob_d", "am_d", "bm_d", "pb")
    out: dict[str, object] = {k: stack(k) for k in keys}
    for k in ("r", "rd", "rdd", "noise"):
        out[k] = pad(k, n_max)
    for k in ("gain", "omega", "w0"):
        out[k] = pad(k, nf_max)
    out["features"] = pad("features", nf_max, np.int64)
    out["substeps"] = stack("substeps", np.int64)
    out["ts"] = stack("ts")
    out["law"] = stack("law", np.int64)
    out["delay"] = stack("delay", np.int64)
    out["n_steps"] = np.array([i.n_steps for i in inputs], dtype=np.int64)
    out["n_features"] = np.array([i.n_features for i in inputs], dtype=np.int64)
    out["e_out"] = np.full((nrun, n_max), np.nan)
    out["w_out"] = np.zeros((nrun, nf_max))
    return out


def run_batch(inputs: list[KernelInputs]) -> list[RunOutput]:
    """Run prepared runs in parallel threads (:func:`kernel.simulate_batch`), no traces.

    Gives the same error signals as :func:`run` on each input, bit for bit.
    """
    args = batch_args(inputs)
    status, done = K.simulate_batch(**args)
    outs = []
    for j, inp in enumerate(inputs):
        e = args["e_out"][j, : inp.n_steps].copy()
        st = int(status[j])
        if st != K.STATUS_OK:
            e[int(done[j]) :] = np.nan
        outs.append(
            RunOutput(
                status=st,
                reason=STATUS_REASONS[st],
                samples_done=int(done[j]),
                e=e,
                w_final=args["w_out"][j, : inp.n_features].copy(),
                substeps=inp.substeps,
            )
        )
    return outs
