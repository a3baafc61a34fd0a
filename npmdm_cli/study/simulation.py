"""From one resolved run (a scenario and one controller) to the kernel's inputs and back.

:func:`prepare` assembles the kernel's typed inputs
(:class:`npmdm_cli.engine.inputs.Inputs`) from the packing functions of
:mod:`npmdm_cli.study.packing`: the per-run record, the plant, the signals, the discretised
filters, the nominal loop, the reference model, the adaptive law and the observer.
:func:`run` and :func:`run_batch` call the compiled kernel and return the error signal, the
final weights and, on request, the traces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from npmdm_cli.config.schema import ControllerConfig, ExperimentConfig
from npmdm_cli.control.design import Design
from npmdm_cli.control.observer import ObserverDesign
from npmdm_cli.engine import inputs as I
from npmdm_cli.engine.codes import STATUS_OK, STATUS_REASONS, TRACE_COLUMNS
from npmdm_cli.models.friction import stribeck_force_array
from npmdm_cli.models.parameters import PlantParameters
from npmdm_cli.models.plant_setup import P_DELTA, P_FC, P_FORCE, P_FS, P_KATG, P_SIGMA, P_SIGN, P_VS
from npmdm_cli.study.designs import make_design, observer_design
from npmdm_cli.study.packing import (
    filters,
    law_inputs,
    nominal_inputs,
    observer_inputs,
    plant_inputs,
    reference_model,
    run_record,
    signals,
)
from npmdm_cli.study.scenario import scenario_inputs, with_outliers

__all__ = [
    "KernelInputs",
    "RunOutput",
    "batch_args",
    "ideal_matched_uncertainty",
    "nominal_error",
    "prepare",
    "run",
    "run_batch",
]


@dataclass
class KernelInputs:
    """One prepared run: the kernel's inputs and what the caller needs to read its outputs."""

    kernel: I.Inputs
    design: Design
    true_plant: PlantParameters
    nominal: PlantParameters
    feature_names: tuple[str, ...] = ()
    observer: ObserverDesign | None = None  # None when the run has no observer

    @property
    def n_steps(self) -> int:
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
    sig = with_outliers(signals(cfg, noise_seed), cfg, noise_seed)
    od = observer_design(cfg, ctrl, design)
    kernel = I.Inputs(
        run=run_record(cfg, ctrl, design, sig.r.shape[0], nominal, true),
        plant=plant_inputs(cfg, true),
        signals=sig,
        filters=filters(cfg, nominal),
        nominal=nominal_inputs(cfg, ctrl, design),
        model=reference_model(cfg, design, nominal),
        law=law_inputs(ctrl),
        observer=observer_inputs(od),
        scenario=scenario_inputs(cfg, sig.r.shape[0]),
    )
    return KernelInputs(
        kernel=kernel,
        design=design,
        true_plant=true,
        nominal=nominal,
        feature_names=tuple(ctrl.law_features_gains()[1]),
        observer=od,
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
    e: np.ndarray  # error r - x1 per sample [m] (NaN after a divergence)
    w_final: np.ndarray
    substeps: int
    traces: dict[str, np.ndarray] = field(default_factory=dict)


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
    """Run the kernel once; ``trace_every > 0`` keeps every n-th sample of the signals."""
    from npmdm_cli.engine.loop import simulate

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
    )


def nominal_error(cfg: ExperimentConfig, ctrl: ControllerConfig, noise_seed: int) -> np.ndarray:
    """The error of the run's nominal twin: same controller and noise, no scenario."""
    return run(prepare(cfg.model_copy(update={"scenario": None}), ctrl, noise_seed)).e


def batch_args(inputs: list[KernelInputs]) -> tuple[I.Inputs, np.ndarray, np.ndarray]:
    """``(batch, e_out, w_out)`` of :func:`~npmdm_cli.engine.batch.simulate_batch`.

    Signals are padded to the longest run, regressors to the largest feature count; all
    runs must share the filter shapes (the DOB kind).
    """
    from npmdm_cli.engine.batch import stack

    return stack([i.kernel for i in inputs])


def run_batch(inputs: list[KernelInputs]) -> list[RunOutput]:
    """Run prepared runs in parallel threads (``simulate_batch``), no traces.

    Gives the same error signals as :func:`run` on each input, bit for bit.
    """
    from npmdm_cli.engine.batch import simulate_batch

    batch, e_out, w_out = batch_args(inputs)
    status, done = simulate_batch(batch, e_out, w_out)
    outs = []
    for j, inp in enumerate(inputs):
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
            )
        )
    return outs
