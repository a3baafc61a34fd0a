"""A config's ``scenario:`` (:mod:`npmdm_cli.config.scenario`) as the kernel's arrays.

:func:`scenario_inputs` turns the plant events into :class:`npmdm_cli.engine.inputs.Scenario`
rows (which vector, which index, start sample, ramp samples, from, to) and the dropouts into
the sensor's hold mask; :func:`with_outliers` adds the outlier bursts to the sensor noise;
:func:`scenario_states` gives the plant at every scheduled end point, from which
``packing.substeps_for`` takes the RK4 bound of the stiffest one.

Timing: an event at ``at_s`` starts at the first sample ``k0 = ceil(at_s / Ts)`` (the rule
of the metrics window); a ramp of ``ramp_s`` reaches its target at ``k0 + round(ramp_s / Ts)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from npmdm_cli.analysis.recovery import excess_metrics, recovery_metrics
from npmdm_cli.config.scenario import DropoutEvent, OutlierBurst, ParameterEvent, nominal_value
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.sections import FrictionOverrides
from npmdm_cli.engine import inputs as I
from npmdm_cli.models import extended_plant as X
from npmdm_cli.models import plant_setup as P

__all__ = ["first_sample", "scenario_inputs", "scenario_states", "with_outliers"]

#: Kernel slots of every schedulable parameter: (vector, index), vector 0 = pp, 1 = pe.
SLOTS: dict[str, tuple[int, int]] = {
    "mass_kg": (0, P.P_MASS),
    "stiffness_N_per_m": (0, P.P_STIFF),
    "damping_N_s_per_m": (0, P.P_DAMP),
    "motor_constant_N_per_A": (0, P.P_KM),
    "resistance_coefficient": (0, P.P_KR),
    "friction.coulomb_N": (0, P.P_FC),
    "friction.static_N": (0, P.P_FS),
    "friction.viscous_N_s_per_m": (0, P.P_SIGMA),
    "friction.stribeck_velocity_m_per_s": (0, P.P_VS),
    "friction.shape_factor": (0, P.P_DELTA),
    "external_force_N": (0, P.P_FORCE),
    "lugre.sigma0_N_per_m": (1, X.E_S0),
    "lugre.sigma1_N_s_per_m": (1, X.E_S1),
    "lugre.sigma2_N_s_per_m": (1, X.E_S2),
}
_OUTLIER_STREAM = 0x5CE7  # the outlier signs' own random stream (the noise's is unchanged)


def first_sample(t_s: float, ts: float) -> int:
    """The first sample at or after ``t_s`` (as ``rows.window_slice``)."""
    return int(math.ceil(t_s / ts - 1e-9))


def _plant_schedule(cfg: ExperimentConfig) -> list[tuple[ParameterEvent, float, float]]:
    """``(event, from, to)`` of every plant event, in time order, values chained per name."""
    sc = cfg.scenario
    events = sorted(
        (e for e in (sc.events if sc else []) if isinstance(e, ParameterEvent)),
        key=lambda e: e.at_s,
    )
    now: dict[str, float] = {}
    out = []
    for ev in events:
        base = nominal_value(cfg.plant, ev.parameter)
        v0 = now.get(ev.parameter, base)
        v1 = ev.value if ev.value is not None else ev.factor * base
        now[ev.parameter] = v1
        out.append((ev, v0, v1))
    return out


def scenario_inputs(cfg: ExperimentConfig, n: int) -> I.Scenario:
    """The kernel's :class:`~npmdm_cli.engine.inputs.Scenario` for ``n`` samples.

    With the extended one-mass plant a mass event also writes ``pe[E_M1]``, the mass
    :func:`~npmdm_cli.models.extended_plant.rates` divides by.
    """
    if cfg.scenario is None:
        return I.no_scenario()
    ts = cfg.sample_time_s
    rows: list[tuple[int, int, int, int, float, float]] = []
    for ev, v0, v1 in _plant_schedule(cfg):
        k0, nr = first_sample(ev.at_s, ts), int(round(ev.ramp_s / ts))
        vec, idx = SLOTS[ev.parameter]
        rows.append((vec, idx, k0, nr, v0, v1))
        if ev.parameter == "mass_kg" and cfg.plant.extended:  # one mass (two_mass refused)
            rows.append((1, X.E_M1, k0, nr, v0, v1))
    hold = np.zeros(0, np.uint8)
    drops = [e for e in cfg.scenario.events if isinstance(e, DropoutEvent)]
    if drops:
        hold = np.zeros(n, np.uint8)
        for ev in drops:
            k0 = first_sample(ev.at_s, ts)
            hold[k0 : k0 + ev.samples] = 1
    cols = list(zip(*rows, strict=True)) if rows else [()] * 6
    return I.Scenario(
        vec=np.array(cols[0], np.int64),
        idx=np.array(cols[1], np.int64),
        k0=np.array(cols[2], np.int64),
        n_ramp=np.array(cols[3], np.int64),
        v0=np.array(cols[4], np.float64),
        v1=np.array(cols[5], np.float64),
        hold=hold,
    )


def outlier_signal(cfg: ExperimentConfig, n: int, noise_seed: int) -> np.ndarray:
    """The outliers of every burst (m, per sample): ``+-amplitude_m`` on the burst's samples."""
    out = np.zeros(n)
    ts = cfg.sample_time_s
    bursts = [
        e for e in (cfg.scenario.events if cfg.scenario else []) if isinstance(e, OutlierBurst)
    ]
    for j, ev in enumerate(bursts):
        k0, k1 = first_sample(ev.at_s, ts), min(n, first_sample(ev.end_s, ts))
        m = max(k1 - k0, 0)
        if ev.sign == "positive":
            sign = np.ones(m)
        elif ev.sign == "alternating":
            sign = np.where(np.arange(m) % 2 == 0, 1.0, -1.0)
        else:
            rng = np.random.default_rng([noise_seed, _OUTLIER_STREAM, j])
            sign = np.where(rng.random(m) < 0.5, -1.0, 1.0)
        out[k0:k1] += ev.amplitude_m * sign
    return out


def with_outliers(sig: I.Signals, cfg: ExperimentConfig, noise_seed: int) -> I.Signals:
    """``sig`` with the outlier bursts added to its noise (unchanged without any)."""
    if cfg.scenario is None or not any(isinstance(e, OutlierBurst) for e in cfg.scenario.events):
        return sig
    n = sig.noise.shape[0]
    return sig._replace(noise=sig.noise + outlier_signal(cfg, n, noise_seed))


def _plant_update(plant, name: str, value: float):
    """``plant`` (a ``schema.PlantConfig``) with the dotted key ``name`` set to ``value``."""
    if name.startswith("friction."):
        key = name.split(".", 1)[1]
        fr = plant.friction.model_copy(update={key: value}) if plant.friction else None
        if fr is None:
            fr = FrictionOverrides(**{key: value})
        return plant.model_copy(update={"friction": fr})
    if name.startswith("lugre."):
        key = name.split(".", 1)[1]
        return plant.model_copy(update={"lugre": plant.lugre.model_copy(update={key: value})})
    return plant.model_copy(update={name: value})


def scenario_states(cfg: ExperimentConfig) -> Iterator[ExperimentConfig]:
    """``cfg`` without its scenario, at t = 0 and after each plant event (substep bounds)."""
    base = cfg.model_copy(update={"scenario": None})
    yield base
    plant = cfg.plant
    for ev, _, v1 in _plant_schedule(cfg):
        plant = _plant_update(plant, ev.parameter, v1)
        yield base.model_copy(update={"plant": plant})


def scenario_recovery(
    cfg: ExperimentConfig, e: np.ndarray, e_nominal: np.ndarray | None = None
) -> dict[str, float]:
    """:mod:`~npmdm_cli.analysis.recovery` metrics after each event time.

    Events that start together form one episode; the first episode's metrics are the
    plain :data:`~npmdm_cli.analysis.recovery.RECOVERY_COLUMNS`, a later one's carry the
    prefix ``event<j>_`` (j = 2, 3, ...). Each episode's window ends where the next begins.
    With ``e_nominal`` (:func:`~npmdm_cli.study.simulation.nominal_error`) the excess over the nominal twin too.
    """
    sc = cfg.scenario
    band = sc.recovery
    ts = cfg.sample_time_s
    starts = sorted({ev.at_s for ev in sc.events})
    out: dict[str, float] = {}
    for j, t_ev in enumerate(starts):
        t_end = starts[j + 1] if j + 1 < len(starts) else None
        m = recovery_metrics(
            e, ts, t_ev, factor=band.factor, floor_m=band.floor_m, pre_s=band.pre_s,
            t_start_s=cfg.metrics.window_s[0], t_end_s=t_end,
        )  # fmt: skip
        if e_nominal is not None:
            m.update(excess_metrics(e, e_nominal, ts, t_ev, floor_m=band.floor_m, t_end_s=t_end))
        out.update({(f"event{j + 1}_{k}" if j else k): v for k, v in m.items()})
    return out
