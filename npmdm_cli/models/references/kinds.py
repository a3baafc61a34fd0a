"""The kinds of the ``reference`` section: the parameters of each signal, a union on ``kind``.

Each kind holds the parameters of one signal of this package: :class:`SineReference` and
:class:`ConstantReference` those of :mod:`~.periodic`; :class:`MultiStepReference` and
:class:`DoubleStepReference` the jerk-limited steps of Section 5.2 (:mod:`~.steps`, with
the limit law :class:`StepLimitLaw`); :class:`VelocitySegmentsReference` the velocity
segments of the friction identification (:mod:`~.segments`). Whether the plant can follow
a reference is an experiment-level check, :mod:`npmdm_cli.config.references`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from npmdm_cli.models.parameters import NonNegative, Positive, Strict
from npmdm_cli.models.references.moves import (
    DEFAULT_A_MAX_M_S2,
    DEFAULT_ACCEL_EXPONENT,
    DEFAULT_J_MAX_M_S3,
    DEFAULT_JERK_EXPONENT,
    DEFAULT_V_MAX_M_S,
    check_limits,
    scaled_limits,
)
from npmdm_cli.models.references.segments import VelocitySegments, velocity_segments_duration
from npmdm_cli.models.references.steps import MultiStep

__all__ = [
    "ConstantReference",
    "DoubleStepReference",
    "MultiStepReference",
    "Reference",
    "SineReference",
    "StepLimitLaw",
    "StepReference",
    "VelocitySegmentsReference",
]


class SineReference(Strict):
    """``r = A sin(2 pi f t + phi) + offset``."""

    kind: Literal["sine"]
    amplitude_m: NonNegative
    frequency_hz: Positive
    phase_rad: float = 0.0
    offset_m: float = 0.0

    def extremes(self) -> tuple[str, list[float]]:
        """``(key, positions)``: the positions where the reference rests or turns."""
        key = "amplitude_m" if self.amplitude_m >= abs(self.offset_m) else "offset_m"
        return key, [self.offset_m + self.amplitude_m, self.offset_m - self.amplitude_m]


class ConstantReference(Strict):
    kind: Literal["constant"]
    value_m: float = 0.0

    def extremes(self) -> tuple[str, list[float]]:
        return "value_m", [self.value_m]


class StepLimitLaw(Strict):
    """How a step reference's acceleration and jerk limits follow its maximum velocity.

    ``a_max = a_ref (v_max / v_ref)^p_a``, ``j_max = j_ref (v_max / v_ref)^p_j``
    (:func:`~npmdm_cli.models.references.moves.scaled_limits`; ``limits: fixed``: p = 0; the
    exponents only with ``limits: scaled``, default 2 and 3). Section 5.2 leaves these open:
    hypotheses, tabled in ``docs/machine-model.md`` ("Reference and measurement unknowns").
    """

    v_ref_m_s: Positive = Field(DEFAULT_V_MAX_M_S, description="the speed of a_ref, j_ref")
    a_ref_m_s2: Positive = Field(DEFAULT_A_MAX_M_S2, description="acceleration limit at v_ref")
    j_ref_m_s3: Positive = Field(DEFAULT_J_MAX_M_S3, description="jerk limit at v_ref")
    accel_exponent: float | None = Field(None, description="p_a of a ~ v^p_a")
    jerk_exponent: float | None = Field(None, description="p_j of j ~ v^p_j")


class StepReference(Strict):
    """The keys the step references share: the limits of their moves (Section 5.2).

    Without ``a_max_m_s2`` / ``j_max_m_s3`` the limits are those of :class:`StepLimitLaw`
    (``scaling``), fixed (the Section 5.2 defaults) or ``scaled`` with ``v_max`` (so that a
    10 mm step reaches 1-5 mm/s, Figures 53-54). ``profile``: the jerk-limited seven-segment
    S-curve or the trapezoid (no jerk limit); the thesis says only "smooth" (a hypothesis).
    """

    v_max_m_s: Positive = 1e-3
    a_max_m_s2: Positive | None = Field(None, description="acceleration limit; default: scaling")
    j_max_m_s3: Positive | None = Field(None, description="jerk limit; default: scaling")
    limits: Literal["fixed", "scaled"] = Field("fixed", description="how scaling sets them")
    profile: Literal["s_curve", "trapezoid"] = Field("s_curve", description="of each move")
    scaling: StepLimitLaw = Field(StepLimitLaw(), description="the limit law")

    def step_limits(self) -> tuple[float, float | None]:
        """``(a_max, j_max)``: the explicit limits, else :class:`StepLimitLaw`'s (``j_max``
        None for ``profile: trapezoid``); a ValueError for a limit that is not finite > 0."""
        law = self.scaling
        if self.limits == "scaled":
            p_a = DEFAULT_ACCEL_EXPONENT if law.accel_exponent is None else law.accel_exponent
            p_j = DEFAULT_JERK_EXPONENT if law.jerk_exponent is None else law.jerk_exponent
            a_law, j_law = scaled_limits(
                self.v_max_m_s, law.v_ref_m_s, law.a_ref_m_s2, law.j_ref_m_s3, p_a, p_j
            )
        else:
            a_law, j_law = law.a_ref_m_s2, law.j_ref_m_s3
        a_max = self.a_max_m_s2 if self.a_max_m_s2 is not None else a_law
        j_max = self.j_max_m_s3 if self.j_max_m_s3 is not None else j_law
        if self.profile == "trapezoid":
            j_max = None
        check_limits(self.v_max_m_s, a_max, j_max)
        return a_max, j_max

    def _moves(self, waypoints: list[float], dwell: Any, initial: float) -> MultiStep:
        limits = self.step_limits()
        return MultiStep(waypoints, dwell, self.v_max_m_s, *limits, self.start_s, initial)

    @model_validator(mode="after")
    def _law(self) -> StepReference:
        law = self.scaling
        given = [k for k in ("accel_exponent", "jerk_exponent") if getattr(law, k) is not None]
        if given and self.limits != "scaled":
            raise ValueError(
                f"scaling.{given[0]}: the limits scale with v_max only with limits: scaled"
            )
        if self.profile == "trapezoid" and self.j_max_m_s3 is not None:
            raise ValueError("j_max_m_s3: profile trapezoid has no jerk limit")
        self.step_limits()  # ValueError: a law whose limit overflows or vanishes
        return self


class MultiStepReference(StepReference):
    """Smooth moves through waypoints with dwell times (Section 5.2, Figure 51); the thesis
    gives neither (hypotheses a calibration can fit, ``reference.waypoints_m.0``)."""

    kind: Literal["multi_step"]
    waypoints_m: list[float] = Field(min_length=1)
    dwell_s: NonNegative | list[NonNegative] = 1.0
    start_s: NonNegative = 0.0
    initial_m: float = 0.0

    @model_validator(mode="after")
    def _dwell_per_waypoint(self) -> MultiStepReference:
        if isinstance(self.dwell_s, list) and len(self.dwell_s) != len(self.waypoints_m):
            raise ValueError(
                f"dwell_s: {len(self.dwell_s)} values for {len(self.waypoints_m)} waypoints"
            )
        return self

    def spec(self) -> MultiStep:
        """These parameters as the :class:`~npmdm_cli.models.references.steps.MultiStep`."""
        return self._moves(self.waypoints_m, self.dwell_s, self.initial_m)

    def extremes(self) -> tuple[str, list[float]]:
        return "waypoints_m", [self.initial_m, *self.waypoints_m]


class DoubleStepReference(StepReference):
    """0 -> height -> 0 as a smooth profile (Section 5.2, Figures 48-50)."""

    kind: Literal["double_step"]
    height_m: float
    dwell_s: NonNegative = 1.0
    start_s: NonNegative = 0.0

    def spec(self) -> MultiStep:
        """This double step as the :class:`~npmdm_cli.models.references.steps.MultiStep` it is."""
        return self._moves([self.height_m, 0.0], self.dwell_s, 0.0)

    def extremes(self) -> tuple[str, list[float]]:
        return "height_m", [0.0, self.height_m]


class VelocitySegmentsReference(Strict):
    """Constant-velocity segments both ways over log-spaced speeds (friction identification)."""

    kind: Literal["velocity_segments"]
    v_min_m_s: Positive = Field(5.0e-5, description="lowest cruise speed")
    v_max_m_s: Positive = Field(4.0e-3, description="highest cruise speed")
    n_levels: int = Field(14, ge=1, le=1000, description="log-spaced speeds")
    dwell_s: Positive = Field(1.0, description="cruise time per direction (at most)")
    stroke_m: tuple[float, float] = Field((3.75e-3, 5.25e-3), description="(low, high) in m")
    a_max_m_s2: Positive = 0.1
    j_max_m_s3: Positive | None = 5.0
    rest_s: NonNegative = Field(0.2, description="hold after each move")
    start_s: NonNegative = 0.5
    initial_m: float | None = Field(None, description="start position; default stroke low")

    def spec(self) -> VelocitySegments:
        """These parameters as the
        :class:`~npmdm_cli.models.references.segments.VelocitySegments`."""
        return VelocitySegments(**self.model_dump(exclude={"kind"}))

    def extremes(self) -> tuple[str, list[float]]:
        """The stroke's ends, between which it moves, and ``initial_m``, where it starts."""
        return "stroke_m", [*self.stroke_m, *([] if self.initial_m is None else [self.initial_m])]

    @model_validator(mode="after")
    def _feasible(self) -> VelocitySegmentsReference:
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
