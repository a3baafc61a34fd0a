"""Robustness scenarios: events on the TRUE plant and the sensor during a run.

The controller's design, reference model and features stay nominal (Section 6: a precision
machine "should not undergo drastic changes"; these events test what happens when it does).
The keys, and which events are refused, are tabled in ``docs/robustness.md``; the kernel's
arrays are built by :mod:`npmdm_cli.study.scenario`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, ValidationInfo, model_validator

from npmdm_cli.config.errors import suggest
from npmdm_cli.models.parameters import NonNegative, Positive, Strict

#: Schedulable plant parameters (dotted keys of ``plant:``) and whether they must stay > 0
#: (True), >= 0 (False) or may take any sign (None).
PARAMETERS: dict[str, bool | None] = {
    "mass_kg": True,
    "stiffness_N_per_m": True,
    "damping_N_s_per_m": False,
    "motor_constant_N_per_A": True,
    "resistance_coefficient": True,
    "friction.coulomb_N": False,
    "friction.static_N": False,
    "friction.viscous_N_s_per_m": False,
    "friction.stribeck_velocity_m_per_s": True,
    "friction.shape_factor": True,
    "external_force_N": None,
    "lugre.sigma0_N_per_m": True,
    "lugre.sigma1_N_s_per_m": False,
    "lugre.sigma2_N_s_per_m": False,
}


class ParameterEvent(Strict):
    """A plant parameter changes at ``at_s``: a step, or a linear ramp over ``ramp_s``."""

    kind: Literal["plant"]
    parameter: str = Field(description="dotted plant key, e.g. mass_kg, friction.coulomb_N")
    at_s: NonNegative = Field(description="start of the change (s)")
    ramp_s: NonNegative = Field(0.0, description="0: a step; else a linear ramp (s)")
    factor: Positive | None = Field(None, description="new = factor * value at t = 0")
    value: float | None = Field(None, description="new absolute value (SI)")

    @model_validator(mode="after")
    def _known_and_one_target(self) -> ParameterEvent:
        if self.parameter not in PARAMETERS:
            guess = suggest(self.parameter, list(PARAMETERS))
            hint = f"did you mean {guess!r}?" if guess else f"known: {', '.join(PARAMETERS)}"
            raise ValueError(f"parameter: unknown plant parameter ({hint})")
        if (self.factor is None) == (self.value is None):
            raise ValueError("factor: give exactly one of 'factor' and 'value'")
        sign = PARAMETERS[self.parameter]
        if self.value is not None and sign is not None:
            if self.value < 0 or (sign and self.value == 0):
                bound = "> 0" if sign else ">= 0"
                raise ValueError(f"value: {self.parameter} must stay {bound}")
        return self

    @property
    def end_s(self) -> float:
        return self.at_s + self.ramp_s


class OutlierBurst(Strict):
    """Sensor outliers: ``+-amplitude_m`` added to every reading in ``[at_s, at_s + duration_s)``."""

    kind: Literal["outliers"]
    at_s: NonNegative
    duration_s: Positive
    amplitude_m: Positive = Field(le=1e-2)
    sign: Literal["random", "positive", "alternating"] = "random"

    @property
    def end_s(self) -> float:
        return self.at_s + self.duration_s


class DropoutEvent(Strict):
    """The sensor holds its last reading for ``samples`` samples from ``at_s`` on."""

    kind: Literal["dropout"]
    at_s: Positive
    samples: int = Field(ge=1, le=10_000_000)


Event = Annotated[ParameterEvent | OutlierBurst | DropoutEvent, Field(discriminator="kind")]


class RecoveryBand(Strict):
    """``max(factor * RMS(e before the first event), floor_m)``: the band |e| must stay in
    (:func:`npmdm_cli.analysis.recovery.recovery_metrics`)."""

    factor: Positive = 3.0
    floor_m: Positive = 1.0e-9
    pre_s: Positive = Field(1.0, description="length of the pre-event RMS window (s)")


class ScenarioConfig(Strict):
    """Scheduled events on the true plant and the sensor (module docstring)."""

    events: list[Event] = Field(min_length=1, max_length=100)
    recovery: RecoveryBand = RecoveryBand()


def nominal_value(plant: Any, name: str) -> float:
    """The true plant's value of ``name`` at t = 0 (``plant`` a ``schema.PlantConfig``)."""
    if name == "external_force_N":
        return float(plant.external_force_N)
    if name.startswith("lugre."):
        keys = ("lugre.sigma0_N_per_m", "lugre.sigma1_N_s_per_m", "lugre.sigma2_N_s_per_m")
        return float(plant.lugre.values(plant.resolved())[keys.index(name)])
    node: Any = plant.resolved()
    for part in name.split("."):
        node = getattr(node, part)
    return float(node)


def _event_problem(index: int, ev: Any, data: dict[str, Any]) -> str | None:
    """A problem of one event against the experiment (duration, plant kind), or None."""
    where = f"events.{index}"
    duration, ts, plant = data.get("duration_s"), data.get("sample_time_s"), data.get("plant")
    if duration is not None:
        if ev.at_s >= duration:
            return f"{where}.at_s: {ev.at_s:g} s is not before duration_s {duration:g} s"
        end = ev.at_s + ev.samples * (ts or 0.0) if isinstance(ev, DropoutEvent) else ev.end_s
        if end > duration:
            return f"{where}: ends at {end:g} s, after duration_s {duration:g} s"
    if plant is None or not isinstance(ev, ParameterEvent):
        return None
    lugre = plant.friction_model == "lugre"
    if ev.parameter.startswith("lugre.") and not lugre:
        return f"{where}.parameter: {ev.parameter} needs plant.friction_model: lugre"
    if ev.parameter == "friction.viscous_N_s_per_m" and lugre:
        return (
            f"{where}.parameter: with the LuGre plant the viscous term is "
            "lugre.sigma2_N_s_per_m; schedule that instead"
        )
    if ev.parameter == "mass_kg" and plant.two_mass is not None:
        return f"{where}.parameter: a mass event is not defined for the two-mass plant"
    if ev.value is not None:
        return None
    if ev.factor is not None and nominal_value(plant, ev.parameter) == 0.0:
        return f"{where}.factor: {ev.parameter} is 0 at t = 0; give a 'value'"
    return None


def _overlap_problem(events: list[Any]) -> str | None:
    """Two events on one parameter whose spans overlap, or None."""
    spans: dict[str, list[tuple[float, float, int]]] = {}
    for i, ev in enumerate(events):
        if isinstance(ev, ParameterEvent):
            spans.setdefault(ev.parameter, []).append((ev.at_s, ev.end_s, i))
    for name, items in spans.items():
        items.sort()
        for (start0, end, i), (start, _, j) in zip(items, items[1:], strict=False):
            if start < end or start == start0:
                return f"events.{j}.at_s: overlaps event {i} on {name} (ends at {end:g} s)"
    return None


def _check(sc: ScenarioConfig | None, info: ValidationInfo) -> ScenarioConfig | None:
    """The validated section against the fields validated before it (``info.data``)."""
    if sc is None:
        return None
    problem = _overlap_problem(sc.events)
    for i, ev in enumerate(sc.events):
        problem = problem or _event_problem(i, ev, info.data)
    if problem:
        raise ValueError(problem)
    return sc


#: The type of ``ExperimentConfig.scenario`` (declared after duration_s, sample_time_s and
#: plant, so that ``info.data`` holds them).
ScenarioField = Annotated[ScenarioConfig | None, AfterValidator(_check)]
