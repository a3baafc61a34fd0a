"""The loop's sections of an experiment config (:class:`~npmdm_cli.config.schema.ExperimentConfig`).

The true plant of Eq. (1)-(3), the design model and weights of Eq. (16)-(19) and (44), the
interferometer, the differentiator of Eq. (4) and the DOB of Section 1.4.7. The options of
the machine extensions (the plant's :class:`PlantExtensions`, the sensor's correlation and
periodic error, the DOB's nominal model) are off by default, leaving the thesis's model;
their keys are tabled in ``docs/machine-model.md`` ("Model extensions"). Each option class
lives next to its physics, whose kernel functions stay numba-free until the engine loads:
:mod:`npmdm_cli.models.lugre`, ``actuator``, ``structure``, ``sensor``, the coefficient bound
of ``position_force`` and the DOB's nominal model in :mod:`npmdm_cli.control.dob`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from npmdm_cli.control.dob import DOB_KINDS, DobNominalConfig
from npmdm_cli.models.actuator import ActuatorConfig
from npmdm_cli.models.friction import sign_code
from npmdm_cli.models.lugre import LugreConfig
from npmdm_cli.models.parameters import (
    PARAMETER_SETS,
    NonNegative,
    ParameterSetName,
    PlantParameters,
    Positive,
    Strict,
)
from npmdm_cli.models.parameters.table11 import TABLE11_Q_LQR, TABLE11_R_LQR
from npmdm_cli.models.position_force import MAX_DEGREE
from npmdm_cli.models.sensor import PeriodicErrorConfig
from npmdm_cli.models.structure import TwoMassConfig
from npmdm_cli.util.memo import Memo

DobKind = Literal[tuple(DOB_KINDS)]  # type: ignore[valid-type]


class PlantExtensions(Strict):
    """Plant options beyond Eq. (1)-(3); mixed into ``PlantConfig``."""

    friction_model: Literal["stribeck", "lugre"] = Field("stribeck", description="Eq. (3) or LuGre")
    lugre: LugreConfig = LugreConfig()
    actuator: ActuatorConfig = ActuatorConfig()
    position_force_N_per_m_k: list[float] = Field(
        default_factory=list, max_length=MAX_DEGREE + 1, description="F_x = sum a_k x1^k"
    )
    two_mass: TwoMassConfig | None = None

    @property
    def extended(self) -> bool:
        """Whether the plant needs the extended RK4 step (any plant option on)."""
        return (
            self.friction_model == "lugre"
            or self.actuator.active
            or any(a != 0.0 for a in self.position_force_N_per_m_k)
            or self.two_mass is not None
        )

    def extension_kwargs(self, plant: PlantParameters) -> dict[str, object]:
        """Keyword arguments of :func:`npmdm_cli.models.extended_plant.pack_extensions`."""
        return {
            "lugre": self.lugre.values(plant) if self.friction_model == "lugre" else None,
            "lugre_integrator": self.lugre.integrator,
            "actuator_tau_s": self.actuator.time_constant_s,
            "actuator_gain": self.actuator.gain_scale,
            "two_mass": self.two_mass.values() if self.two_mass is not None else None,
            "position_coeffs": tuple(self.position_force_N_per_m_k),
        }

    def extension_problem(self, plant: PlantParameters) -> str | None:
        """A cross-field problem with the resolved plant, or None."""
        fr = plant.friction
        if self.friction_model == "lugre" and min(fr.coulomb_N, fr.static_N) <= 0.0:
            return (
                "plant.friction_model: lugre needs friction.coulomb_N and static_N > 0 "
                "(g(v) of Eq. 3 divides the bristle rate)"
            )
        if self.two_mass is not None and not self.two_mass.measured_mass_kg < plant.mass_kg:
            return (
                f"plant.two_mass.measured_mass_kg: {self.two_mass.measured_mass_kg:g} kg must "
                f"be less than the plant's mass {plant.mass_kg:g} kg"
            )
        return None


#: Default ``k_atg`` of the atan sign approximation (Section 1.4.2 gives none); see README
#: "Assumptions" for how it was chosen.
DEFAULT_K_ATG = 100.0
#: RK4 substeps per sample beyond which a run would take hours: refused at validation.
MAX_SUBSTEPS = 10_000


class FrictionOverrides(Strict):
    """Overrides of the Stribeck parameters of Eq. (3); unset keys keep the named set's."""

    coulomb_N: NonNegative | None = None
    static_N: NonNegative | None = None
    viscous_N_s_per_m: NonNegative | None = None
    stribeck_velocity_m_per_s: Positive | None = None
    shape_factor: Positive | None = None


class ModelSpec(Strict):
    """A named parameter set (Table 1 or Table 10) with per-key overrides."""

    parameters: ParameterSetName
    mass_kg: Positive | None = None
    stiffness_N_per_m: Positive | None = None
    damping_N_s_per_m: NonNegative | None = None
    motor_constant_N_per_A: Positive | None = None
    resistance_coefficient: Positive | None = None
    friction: FrictionOverrides | None = None

    def resolved(self) -> PlantParameters:
        """The named set with the overrides applied, memoized on the ``repr`` of every field
        of a spec (``-0.0`` apart from ``0.0``): a sweep resolves the same specs in every
        stage of every run."""
        fields = (repr(getattr(self, name)) for name in ModelSpec.model_fields)
        return _RESOLVED.get((id(PARAMETER_SETS[self.parameters]), *fields), self._resolve)

    def _resolve(self) -> PlantParameters:
        base = PARAMETER_SETS[self.parameters].model_dump()
        top = self.model_dump(include=set(PlantParameters.model_fields), exclude_none=True)
        friction = self.friction.model_dump(exclude_none=True) if self.friction else {}
        return PlantParameters(**{**base, **top, "friction": {**base["friction"], **friction}})


_RESOLVED: Memo[PlantParameters] = Memo(256)


class PlantConfig(ModelSpec, PlantExtensions):
    """The simulated ("true") plant, Eq. (1)-(3); default Table 10."""

    parameters: ParameterSetName = "table10"
    sign: Literal["atan", "exact"] = Field("atan", description="sign(x2) in Eq. (3)")
    k_atg: Positive = DEFAULT_K_ATG
    substeps: int | Literal["auto"] = Field("auto", description="RK4 substeps per sample")

    initial_state: tuple[float, float] = (0.0, 0.0)
    saturation: tuple[float, float] = Field((-0.4, 0.75), description="[u_min, u_max], 1.4.1")
    position_bound_m: Positive = Field(0.1, description="|x1| past it: the run diverged")
    external_force_N: float = Field(0.0, description="constant force on the stage (for tests)")
    input_delay_samples: int = Field(0, ge=0, le=1000, description="control to actuator")

    @field_validator("substeps")
    @classmethod
    def _substeps_in_range(cls, v: int | str) -> int | str:
        if isinstance(v, int) and v < 1:
            raise ValueError("must be >= 1 or 'auto'")
        if isinstance(v, int) and v > MAX_SUBSTEPS:
            raise ValueError(f"at most {MAX_SUBSTEPS} substeps per sample")
        return v

    @model_validator(mode="after")
    def _saturation_ordered(self) -> PlantConfig:
        lo, hi = self.saturation
        if not lo < hi:
            raise ValueError(f"saturation: low ({lo}) must be < high ({hi})")
        problem = self.extension_problem(self.resolved())  # the machine extensions
        if problem is not None:
            raise ValueError(problem)
        return self

    def extended_substeps(self, sample_time_s: float, reference_speed_m_s: float) -> int:
        """RK4 substeps per sample of the extended plant (``models.extended_plant``)."""
        from npmdm_cli.models.extended_plant import extended_substeps

        true = self.resolved()
        sign, ext = sign_code(self.sign), self.extension_kwargs(true)
        return extended_substeps(true, sign, self.k_atg, ext, sample_time_s, reference_speed_m_s)


class DesignConfig(ModelSpec):
    """Design model and weights of Section 1.4.4 (Eq. 16-19) and the Lyapunov Q of Eq. (44)."""

    parameters: ParameterSetName = "table1"
    q_lqr: tuple[NonNegative, NonNegative, NonNegative] = TABLE11_Q_LQR
    r_lqr: Positive = TABLE11_R_LQR
    lyapunov_q: tuple[Positive, Positive, Positive] = (1.0, 1.0, 1.0)
    reference_model: Literal["sampled", "continuous"] = Field(
        "sampled", description="x_m: the sampled nominal loop, or ZOH of A_m of Eq. (42)"
    )


class SensorConfig(Strict):
    """Interferometer: additive Gaussian noise and optional quantisation (Sections 1.4.1, 4.2)."""

    correlation_time_s: float = Field(
        0.0, ge=0, le=1e3, description="first-order Gauss-Markov noise of the same sigma; 0 = white"
    )
    periodic_error: PeriodicErrorConfig = PeriodicErrorConfig()
    noise_std_m: NonNegative = Field(0.0, description="noise standard deviation (4.2: 1e-9 m)")
    quantisation_m: NonNegative = Field(0.0, description="resolution, e.g. 5e-12 m; 0 = none")
    delay_samples: int = Field(0, ge=0, le=1000, description="latency of the reading")


class EstimatorConfig(Strict):
    """Velocity estimation by the differentiator of Eq. (4) and the feed-forward derivatives."""

    cutoff_hz: Positive = Field(1000.0, description="1/(2 pi tau) of Eq. (4)")
    derivatives: Literal["analytic", "filter"] = Field("analytic", description="r_dot, r_ddot")
    discretisation: Literal["zoh", "bilinear"] = Field(
        "bilinear",
        description="of the differentiator: bilinear (Tustin, default: 0.5 % gain error at "
        "0.1 Nyquist) or zoh (3.2 % low at Ts/tau = 0.63, unusable for the biproper "
        "acceleration output)",
    )
    velocity: Literal["differentiator", "true"] = Field(
        "differentiator", description="x2: Eq. (4) on the measurement, or the true state"
    )

    @model_validator(mode="after")
    def _zoh_needs_analytic(self) -> EstimatorConfig:
        if self.derivatives == "filter" and self.discretisation == "zoh":
            raise ValueError(
                "derivatives: 'filter' needs discretisation 'bilinear' (the ZOH acceleration "
                "output is ~3800x too large at 0.1 Hz)"
            )
        return self


class DobConfig(Strict):
    """Disturbance observer: off, the classical DOB (Section 1.4.7, Q of Eq. 33) or the SNR-DOB."""

    nominal: DobNominalConfig = DobNominalConfig()
    kind: DobKind = Field(
        "none",
        description="classical: d_hat = Q (P_n^-1 y - u); snr: the simple noise-reduction DOB "
        "of the outlook (Ch. 6, Fig. 59), d_hat = Q_d (P_n^-1 y - u) and the controller gets "
        "y_hat = Q_n y + (1 - Q_n) P_n u (our reconstruction; estimators.snr_dob_ss)",
    )
    cutoff_rad_s: Positive = 1000.0
