"""From one resolved run (a scenario and one controller) to the kernel's inputs and back.

:func:`prepare` assembles the kernel's typed inputs
(:class:`npmdm_cli.engine.inputs.Inputs`) from the packing functions of
:mod:`npmdm_cli.study.packing`: the per-run record, the plant, the signals, the discretised
filters, the nominal loop, the reference model, the adaptive law and the observer.
:func:`run` and :func:`run_batch` call the compiled kernel and return the error signal, the
final weights and, on request, the traces.

A run of more than :data:`STREAM_ABOVE_SAMPLES` samples without a scenario is streamed:
its signals are made :data:`CHUNK_SAMPLES` at a time (:class:`~npmdm_cli.study.packing.SignalChunks`),
the kernel resumes its state chunk after chunk (:func:`npmdm_cli.engine.loop.advance`) and
the metrics over the window are accumulated as the error comes
(:class:`~npmdm_cli.analysis.metrics.StreamingMetrics`), so its memory does not grow with
its duration (traces, when kept, do). Shorter runs hold their whole error.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from npmdm_cli.analysis.metrics import METRIC_COLUMNS, StreamingMetrics
from npmdm_cli.config import limits
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.design import Design
from npmdm_cli.control.laws import ControllerConfig
from npmdm_cli.control.observer import ObserverDesign
from npmdm_cli.engine import inputs as I
from npmdm_cli.engine.batch import simulate_batch, stack
from npmdm_cli.engine.codes import N_TRACE, STATUS_OK, STATUS_REASONS, TRACE_COLUMNS
from npmdm_cli.engine.loop import advance, simulate
from npmdm_cli.engine.start import initial_state
from npmdm_cli.models.friction import stribeck_force_array
from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant_setup import P_DELTA, P_FC, P_FORCE, P_FS, P_KATG, P_SIGMA, P_SIGN, P_VS
from npmdm_cli.study.designs import make_design, observer_design
from npmdm_cli.study.packing import (
    SignalChunks,
    filters,
    law_inputs,
    nominal_inputs,
    observer_inputs,
    plant_inputs,
    reference_model,
    run_record,
    signals,
    window_slice,
)
from npmdm_cli.study.scenario import scenario_inputs, with_outliers
from npmdm_cli.util import run_size

__all__ = [
    "CHUNK_SAMPLES",
    "STREAM_ABOVE_SAMPLES",
    "KernelInputs",
    "RunOutput",
    "batch_args",
    "ideal_matched_uncertainty",
    "nominal_error",
    "prepare",
    "run",
    "run_batch",
    "run_statistics",
    "streamed",
]

#: Runs longer than this (samples; 419 s at 10 kHz) are streamed in chunks. Every shipped
#: run is shorter, so its metrics are the whole-record ones of ``error_metrics``.
STREAM_ABOVE_SAMPLES = run_size.STREAM_ABOVE_SAMPLES
#: Samples per chunk of a streamed run (105 s at 10 kHz).
CHUNK_SAMPLES = run_size.CHUNK_SAMPLES


def streamed(cfg: ExperimentConfig) -> bool:
    """True if a run of ``cfg`` is simulated in chunks with streamed metrics.

    Runs with a scenario are not: the recovery metrics compare the whole error with the
    nominal twin's, and the outlier bursts and dropouts are drawn for the whole run.
    """
    n = int(round(cfg.duration_s / cfg.sample_time_s))
    return n > STREAM_ABOVE_SAMPLES and cfg.scenario is None


@dataclass
class KernelInputs:
    """One prepared run: the kernel's inputs and what the caller needs to read its outputs."""

    kernel: I.Inputs
    design: Design
    true_plant: PlantParameters
    nominal: PlantParameters
    feature_names: tuple[str, ...] = ()
    observer: ObserverDesign | None = None  # None when the run has no observer
    #: A streamed run's signal source; ``kernel.signals`` then holds its first chunk only
    chunks: SignalChunks | None = None
    #: The metrics window ``(sample_time_s, window_s)`` of a streamed run
    window: tuple[float, tuple[float, float | None]] | None = None

    @property
    def n_steps(self) -> int:
        if self.chunks is not None:
            return self.chunks.n
        return int(self.kernel.signals.r.shape[0])

    @property
    def n_features(self) -> int:
        return int(self.kernel.law.features.shape[0])

    @property
    def substeps(self) -> int:
        return int(self.kernel.run["substeps"])


def prepare(
    cfg: ExperimentConfig,
    ctrl: ControllerConfig,
    noise_seed: int,
    design: Design | None = None,
) -> KernelInputs:
    """The kernel's inputs for ``cfg`` with controller ``ctrl`` and the noise of ``noise_seed``."""
    design = design if design is not None else make_design(cfg)
    true, nominal = cfg.plant.resolved(), cfg.design.resolved()  # once: each is ~0.1 ms
    chunks = SignalChunks(cfg, noise_seed) if streamed(cfg) else None
    if chunks is not None:
        sig = chunks.take(CHUNK_SAMPLES)
        n = chunks.n
    else:
        sig = with_outliers(signals(cfg, noise_seed), cfg, noise_seed)
        n = sig.r.shape[0]
    od = observer_design(cfg, ctrl, design)
    kernel = I.Inputs(
        run=run_record(cfg, ctrl, design, n, nominal, true),
        plant=plant_inputs(cfg, true),
        signals=sig,
        filters=filters(cfg, nominal),
        nominal=nominal_inputs(cfg, ctrl, design),
        model=reference_model(cfg, design, nominal),
        law=law_inputs(ctrl, cfg.controller_defaults),
        observer=observer_inputs(od),
        scenario=scenario_inputs(cfg, n),
    )
    return KernelInputs(
        kernel=kernel,
        design=design,
        true_plant=true,
        nominal=nominal,
        feature_names=tuple(ctrl.law_features_gains()[1]),
        observer=od,
        chunks=chunks,
        window=(cfg.sample_time_s, cfg.metrics.window_s) if chunks is not None else None,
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


@dataclass
class RunOutput:
    """What one kernel call returns, in numpy form."""

    status: int
    reason: str
    samples_done: int
    e: np.ndarray  # error r - x1 per sample [m] (NaN after a divergence); empty if streamed
    w_final: np.ndarray
    substeps: int
    traces: dict[str, np.ndarray] = field(default_factory=dict)
    #: A streamed run's metrics over its window (``e`` is then not kept), else None
    metrics: dict[str, float] | None = None
    #: Samples in a streamed run's metrics window
    window_samples: int = 0
    #: Fraction of the simulated samples of the metrics window with ``u`` clipped by the
    #: actuator limits (NaN if none of the window was simulated)
    saturation_fraction: float = float("nan")
    #: Largest Euclidean norm of the weights ``W`` that ``u_ad`` used (0 without a law)
    w_norm_max: float = 0.0


def run_statistics(run_rec: np.void, done: int, n_sat: int, w_sq_max: float) -> dict[str, float]:
    """``saturation_fraction`` and ``w_norm_max`` of :class:`RunOutput` from the kernel's counts.

    The fraction is over the window samples ``[win_k0, min(done, win_k1))`` the run reached.
    """
    k0, k1 = int(run_rec["win_k0"]), min(int(done), int(run_rec["win_k1"]))
    frac = int(n_sat) / (k1 - k0) if k1 > k0 else float("nan")
    return {"saturation_fraction": frac, "w_norm_max": float(np.sqrt(w_sq_max))}


def _traces(inputs: KernelInputs, out: I.Outputs, n_kept: int) -> dict[str, np.ndarray]:
    """The kept rows of the trace arrays by name, plus the derived signals."""
    traces = {name: out.trace[:n_kept, i] for i, name in enumerate(TRACE_COLUMNS)}
    traces["W"] = out.w_trace[:n_kept]
    traces["phi"] = out.phi_trace[:n_kept]
    traces["u_ad_terms"] = traces["W"] * traces["phi"]  # Eq. (186)
    traces["delta_ideal"] = ideal_matched_uncertainty(
        traces["x1"],
        traces["x2"],
        traces["u_n"],
        inputs.true_plant,
        inputs.nominal,
        inputs.kernel.plant.pp,
    )
    traces["features"] = np.array(inputs.feature_names, dtype=str)
    return traces


def run(inputs: KernelInputs, trace_every: int = 0) -> RunOutput:
    """Run the kernel once; ``trace_every > 0`` keeps every n-th sample of the signals.

    A streamed run (``inputs.chunks``) is simulated chunk by chunk and returns its metrics
    instead of its error (:func:`_run_streamed`).
    """
    if trace_every > 0:  # the traces' own budget: validate cannot know they are kept
        ts = float(inputs.kernel.run["ts"])
        need = run_size.trace_memory_bytes(inputs.n_steps * ts, ts, inputs.n_features, trace_every)
        if need > limits.RUN_MEMORY_BUDGET_BYTES:
            raise ValueError(
                f"traces of {inputs.n_steps} samples every {trace_every} need "
                f"{need / 2**30:.3g} GiB, over the {limits.RUN_MEMORY_BUDGET_BYTES / 2**30:g} "
                "GiB budget (raise traces.every)"
            )
    if inputs.chunks is not None:
        return _run_streamed(inputs, trace_every)
    out = I.outputs(inputs.n_steps, inputs.n_features, trace_every)
    status, done, w = simulate(inputs.kernel, out, trace_every)
    traces: dict[str, np.ndarray] = {}
    if trace_every > 0:
        traces = _traces(inputs, out, (done + trace_every - 1) // trace_every)
    if status != STATUS_OK:
        out.e[done:] = np.nan
    return RunOutput(
        status=int(status),
        reason=STATUS_REASONS[int(status)],
        samples_done=int(done),
        e=out.e,
        w_final=np.asarray(w),
        substeps=inputs.substeps,
        traces=traces,
        **run_statistics(inputs.kernel.run, done, out.n_sat[0], out.w_sq_max[0]),
    )


def _run_streamed(inputs: KernelInputs, trace_every: int) -> RunOutput:
    """A streamed run: signals, kernel and metrics :data:`CHUNK_SAMPLES` at a time.

    The same samples as one kernel call on the whole signals (``advance`` carries the
    state); after a divergence every metric is NaN, as the whole-record path makes them.
    """
    chunks, (ts, window) = inputs.chunks, inputs.window
    n = inputs.n_steps
    sl = window_slice(n, ts, window)
    acc = StreamingMetrics(sl.stop - sl.start, ts)
    # the trace rows of the whole run (they grow with it), but no whole-run error
    n_rec = (n + trace_every - 1) // trace_every if trace_every > 0 else 0
    nf = inputs.n_features
    traced = I.Outputs(
        np.zeros(0), np.zeros((n_rec, N_TRACE)), np.zeros((n_rec, nf)), np.zeros((n_rec, nf)),
        *I.run_stats(),
    )  # fmt: skip
    e_buf = np.empty(CHUNK_SAMPLES)
    kernel = inputs.kernel
    st = initial_state(kernel)
    status, done = STATUS_OK, 0
    while done < n and status == STATUS_OK:
        k0 = done
        if k0 > 0:
            kernel = kernel._replace(signals=chunks.take(k0 + CHUNK_SAMPLES))
        m = kernel.signals.r.shape[0]
        e = e_buf[:m]
        e.fill(np.nan)
        out = traced._replace(e=e)  # the traces and the run statistics carry on
        status, done = advance(kernel, out, trace_every, st)
        status, done = int(status), int(done)
        lo, hi = max(sl.start, k0), min(sl.stop, done)
        if hi > lo:
            acc.update(e[lo - k0 : hi - k0])
    n_window = sl.stop - sl.start
    metrics: dict[str, float] = {}  # an empty window: no metrics (rows says why)
    if n_window and acc.count == n_window:
        metrics = acc.result()
    elif n_window:  # diverged inside the window: NaN, as the NaN tail makes them
        metrics = dict.fromkeys(METRIC_COLUMNS, float("nan"))
    traces: dict[str, np.ndarray] = {}
    if trace_every > 0:
        traces = _traces(inputs, traced, (done + trace_every - 1) // trace_every)
    return RunOutput(
        status=status,
        reason=STATUS_REASONS[status],
        samples_done=done,
        e=np.zeros(0),
        w_final=np.array(st.w),
        substeps=inputs.substeps,
        traces=traces,
        metrics=metrics,
        window_samples=n_window,
        **run_statistics(kernel.run, done, traced.n_sat[0], traced.w_sq_max[0]),
    )


def nominal_error(cfg: ExperimentConfig, ctrl: ControllerConfig, noise_seed: int) -> np.ndarray:
    """The error of the run's nominal twin: same controller and noise, no scenario."""
    return run(prepare(cfg.model_copy(update={"scenario": None}), ctrl, noise_seed)).e


def batch_args(inputs: list[KernelInputs]) -> tuple[I.Inputs, np.ndarray, np.ndarray]:
    """``(batch, e_out, w_out)`` of :func:`~npmdm_cli.engine.batch.simulate_batch`.

    Signals are padded to the longest run, regressors to the largest feature count; all
    runs must share the filter shapes (the DOB kind).
    """
    return stack([i.kernel for i in inputs])


def run_batch(inputs: list[KernelInputs]) -> list[RunOutput]:
    """Run prepared runs in parallel threads (``simulate_batch``), no traces.

    Gives the same error signals as :func:`run` on each input, bit for bit.
    """
    whole = [i for i in inputs if i.chunks is None]
    streamed_outs = {id(i): run(i) for i in inputs if i.chunks is not None}  # one at a time
    if not whole:
        return [streamed_outs[id(i)] for i in inputs]
    batch, e_out, w_out = batch_args(whole)
    status, done, n_sat, w_sq = simulate_batch(batch, e_out, w_out)
    outs = []
    for j, inp in enumerate(whole):
        e = e_out[j, : inp.n_steps].copy()
        st = int(status[j])
        if st != STATUS_OK:
            e[int(done[j]) :] = np.nan
        outs.append(
            RunOutput(
                status=st,
                reason=STATUS_REASONS[st],
                samples_done=int(done[j]),
                e=e,
                w_final=w_out[j, : inp.n_features].copy(),
                substeps=inp.substeps,
                **run_statistics(inp.kernel.run, done[j], n_sat[j], w_sq[j]),
            )
        )
    by_id = {id(i): o for i, o in zip(whole, outs, strict=True)} | streamed_outs
    return [by_id[id(i)] for i in inputs]
