"""The ``reference`` section: a union of the kinds on ``kind``, and whether the plant can follow it.

Each kind's signal is a function of :mod:`npmdm_cli.models.references` (sine, constant, the
jerk-limited steps of Section 5.2, the velocity segments of the friction identification).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, model_validator

from npmdm_cli.models.parameters import NonNegative, Positive, Strict
from npmdm_cli.models.reach import actuator_range_N, holding_force_N, sine_force_swing_N

if TYPE_CHECKING:
    from npmdm_cli.models.references import VelocitySegments


class SineReference(Strict):
    """``r = A sin(2 pi f t + phi) + offset``."""

    kind: Literal["sine"]
    amplitude_m: NonNegative
    frequency_hz: Positive
    phase_rad: float = 0.0
    offset_m: float = 0.0


class ConstantReference(Strict):
    kind: Literal["constant"]
    value_m: float = 0.0


class MultiStepReference(Strict):
    """Smooth moves through waypoints with dwell times (Section 5.2, Figure 51)."""

    kind: Literal["multi_step"]
    waypoints_m: list[float] = Field(min_length=1)
    dwell_s: NonNegative | list[NonNegative] = 1.0
    v_max_m_s: Positive = 1e-3
    a_max_m_s2: Positive | None = None
    j_max_m_s3: Positive | None = None
    start_s: NonNegative = 0.0
    initial_m: float = 0.0
    limits: Literal["fixed", "scaled"] = Field(
        "fixed",
        description="default a_max/j_max: fixed (Section 5.2 defaults) or scaled with v_max "
        "(a ~ v^2, j ~ v^3, so that a 10 mm step reaches 1-5 mm/s, Figures 53-54)",
    )

    @model_validator(mode="after")
    def _dwell_per_waypoint(self) -> MultiStepReference:
        if isinstance(self.dwell_s, list) and len(self.dwell_s) != len(self.waypoints_m):
            raise ValueError(
                f"dwell_s: {len(self.dwell_s)} values for {len(self.waypoints_m)} waypoints"
            )
        return self


class DoubleStepReference(Strict):
    """0 -> height -> 0 as a smooth profile (Section 5.2, Figures 48-50)."""

    kind: Literal["double_step"]
    height_m: float
    dwell_s: NonNegative = 1.0
    v_max_m_s: Positive = 1e-3
    a_max_m_s2: Positive | None = None
    j_max_m_s3: Positive | None = None
    start_s: NonNegative = 0.0
    limits: Literal["fixed", "scaled"] = "fixed"


class VelocitySegmentsReference(Strict):
    """Constant-velocity segments both ways over log-spaced speeds (friction identification)."""

    kind: Literal["velocity_segments"]
    v_min_m_s: Positive = Field(5.0e-5, description="lowest cruise speed")
    v_max_m_s: Positive = Field(4.0e-3, description="highest cruise speed")
    n_levels: int = Field(14, ge=1, le=1000, description="log-spaced speeds")
    dwell_s: Positive = Field(
        1.0, description="cruise time per direction (shorter if the stroke ends)"
    )
    stroke_m: tuple[float, float] = Field(
        (3.75e-3, 5.25e-3), description="(low, high) positions; inside plant.position_bound_m"
    )
    a_max_m_s2: Positive = 0.1
    j_max_m_s3: Positive | None = 5.0
    rest_s: NonNegative = Field(0.2, description="hold after each move")
    start_s: NonNegative = 0.5
    initial_m: float | None = Field(
        None, description="position before the first move; default stroke low"
    )

    def spec(self) -> VelocitySegments:
        """These parameters as the :class:`~npmdm_cli.models.references.VelocitySegments`."""
        from npmdm_cli.models.references import VelocitySegments

        return VelocitySegments(**self.model_dump(exclude={"kind"}))

    @model_validator(mode="after")
    def _feasible(self) -> VelocitySegmentsReference:
        from npmdm_cli.models.references import velocity_segments_duration

        if self.v_min_m_s > self.v_max_m_s:
            raise ValueError(
                f"v_min_m_s ({self.v_min_m_s}) must be <= v_max_m_s ({self.v_max_m_s})"
            )
        velocity_segments_duration(self.spec())  # ValueError: a stroke too short to cruise
        return self


Reference = Annotated[
    SineReference
    | ConstantReference
    | MultiStepReference
    | DoubleStepReference
    | VelocitySegmentsReference,
    Field(discriminator="kind"),
]


def reference_speed(ref: Any) -> float:
    """Largest |r_dot| (m/s): ``2 pi f A`` of a sine, ``v_max`` of a step profile, else 0."""
    if ref.kind == "sine":
        return 2.0 * math.pi * ref.frequency_hz * ref.amplitude_m
    if ref.kind in ("multi_step", "double_step"):
        return float(ref.v_max_m_s)
    return 0.0


def _extremes(ref: Any) -> tuple[str, list[float]]:
    """``(key, positions)``: the positions where the reference rests or turns."""
    if ref.kind == "sine":
        key = "amplitude_m" if ref.amplitude_m >= abs(ref.offset_m) else "offset_m"
        return key, [ref.offset_m + ref.amplitude_m, ref.offset_m - ref.amplitude_m]
    if ref.kind == "constant":
        return "value_m", [ref.value_m]
    if ref.kind == "multi_step":
        return "waypoints_m", [ref.initial_m, *ref.waypoints_m]
    if ref.kind == "double_step":
        return "height_m", [0.0, ref.height_m]
    if ref.kind == "velocity_segments":  # moves between the stroke's ends, from initial_m
        start = [] if ref.initial_m is None else [ref.initial_m]
        return "stroke_m", [*ref.stroke_m, *start]
    # a new reference kind needs its rule here (not a user error: no ValueError)
    raise NotImplementedError(f"config.references: no rule for reference kind {ref.kind!r}")


def reference_problem(cfg: Any) -> str | None:
    """Why the plant cannot follow ``cfg.reference`` (a config error), or ``None``.

    1. A sine's ``frequency_hz`` is below the Nyquist frequency ``1 / (2 sample_time_s)``.
    2. Every position the reference rests at or turns at lies within
       ``plant.position_bound_m`` (a 1 mm amplitude given as 1 m once "ran" to 7e8 nm).
    3. The actuator can hold it: the force of the linear part of Eq. (1),
       ``c r + d r_dot + m r_ddot - F_ext``, lies within ``k_m k_r [u_min, u_max]``
       (Section 1.4.1): for a sine ``c offset +- A |c - m w^2 + j d w|``, for the steps and
       the constant the static ``c r`` at every rest (``m a_max`` is below 0.01 N by
       default). Friction (Eq. 3) vanishes at rest and the integral action overcomes it.

    With Table 10 and the default saturation the reach is 6.75 N up and 3.6 N down:
    about 19 mm and -10 mm at rest, and a 1 mm sine up to 7.6 Hz.
    """
    ref, plant = cfg.reference, cfg.plant
    nyquist_hz = 0.5 / cfg.sample_time_s
    if ref.kind == "sine" and ref.frequency_hz >= nyquist_hz:
        return (
            f"reference.frequency_hz: {ref.frequency_hz:g} Hz is at or above the Nyquist "
            f"frequency {nyquist_hz:g} Hz of sample_time_s {cfg.sample_time_s:g} s"
        )
    key, positions = _extremes(ref)
    far = max(positions, key=abs)
    if abs(far) > plant.position_bound_m:
        return (
            f"reference.{key}: reaches {far:g} m, beyond plant.position_bound_m "
            f"{plant.position_bound_m:g} m (positions are in metres: 1 mm is 1.0e-3)"
        )
    p, f_ext = plant.resolved(), plant.external_force_N
    low, high = actuator_range_N(p, plant.saturation)
    forces = [holding_force_N(p, f_ext, x) for x in positions]
    if ref.kind == "sine":
        swing = sine_force_swing_N(p, ref.amplitude_m, ref.frequency_hz)
        centre = holding_force_N(p, f_ext, ref.offset_m)
        forces = [centre - swing, centre + swing]
    if min(forces) < low or max(forces) > high:
        worst = min(forces) if min(forces) < low else max(forces)
        return (
            f"reference.{key}: needs {worst:.3g} N from the actuator, beyond its reach "
            f"[{low:.3g}, {high:.3g}] N (k_m k_r times plant.saturation)"
        )
    return None
