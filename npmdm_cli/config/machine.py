"""Config options of the machine extensions, each off by default (then the thesis's model).

Mixed into ``PlantConfig``, ``SensorConfig`` and ``DobConfig`` by
:mod:`npmdm_cli.config.sections`; the keys are tabled in ``docs/machine-model.md`` (section
"Model extensions"), the physics are in :mod:`npmdm_cli.models.lugre`, ``actuator``,
``position_force``, ``structure`` and ``sensor``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from npmdm_cli.models.parameters import (
    PARAMETER_SETS,
    NonNegative,
    PlantParameters,
    Positive,
    Strict,
)

Scale = Annotated[float, Field(gt=0, le=1e3)]
#: Coefficients a_0 ... a_5 of the position force (``models.position_force.MAX_DEGREE`` + 1;
#: not imported, to keep the config numba-free; a test checks they agree).
MAX_POSITION_COEFFS = 6


class LugreConfig(Strict):
    """LuGre bristle parameters (Canudas de Wit et al., IEEE TAC 40(3):419-425, 1995).

    The model is :mod:`npmdm_cli.models.lugre`. Defaults: sigma0 = 2e6 N/m (fits Table 7's
    100 nm excess), sigma1 = 1e3 N s/m (damping ratio ~0.25 of the 172 Hz bristle mode on
    1.7 kg), sigma2 = the plant's viscous term, so that the steady state is Eq. (3). Ignored
    unless ``plant.friction_model`` is ``lugre``.
    """

    sigma0_N_per_m: float = Field(2.0e6, gt=0, le=1e9, description="bristle stiffness")
    sigma1_N_s_per_m: float = Field(1.0e3, ge=0, le=1e6, description="bristle damping")
    sigma2_N_s_per_m: NonNegative | None = Field(
        None, description="viscous term; default the plant's friction.viscous_N_s_per_m"
    )
    integrator: Literal["rk4", "exponential"] = Field(
        "rk4", description="rk4: z in the plant's RK4; exponential: exact z step, Strang split"
    )

    def values(self, plant: PlantParameters) -> tuple[float, float, float]:
        """``(sigma0, sigma1, sigma2)`` with sigma2 defaulted to the plant's viscous term."""
        s2 = self.sigma2_N_s_per_m
        s2 = plant.friction.viscous_N_s_per_m if s2 is None else s2
        return self.sigma0_N_per_m, self.sigma1_N_s_per_m, s2


class ActuatorConfig(Strict):
    """Amplifier/coil lag ``tau_a di/dt = u - i`` and force ``gain_scale k_m k_r i``."""

    time_constant_s: float = Field(0.0, ge=0, le=1.0, description="tau_a; 0 = no lag")
    gain_scale: float = Field(1.0, gt=0, le=10.0, description="actual / nominal k_m k_r")

    @property
    def active(self) -> bool:
        return self.time_constant_s > 0.0 or self.gain_scale != 1.0


class TwoMassConfig(Strict):
    """A structural mode: the measured body ``m_2`` hangs on the actuated one by k12, d12."""

    measured_mass_kg: Positive = Field(description="m_2 (kg), less than the plant's mass")
    stiffness_N_per_m: float = Field(gt=0, le=1e12, description="k12")
    damping_N_s_per_m: float = Field(0.0, ge=0, le=1e7, description="d12")

    def values(self) -> tuple[float, float, float]:
        return self.measured_mass_kg, self.stiffness_N_per_m, self.damping_N_s_per_m


class PlantExtensions(Strict):
    """Plant options beyond Eq. (1)-(3); mixed into ``PlantConfig``."""

    friction_model: Literal["stribeck", "lugre"] = Field(
        "stribeck", description="stribeck: Eq. (3); lugre: dynamic friction with pre-sliding"
    )
    lugre: LugreConfig = LugreConfig()
    actuator: ActuatorConfig = ActuatorConfig()
    position_force_N_per_m_k: list[float] = Field(
        default_factory=list,
        max_length=MAX_POSITION_COEFFS,
        description="F_x(x1) = sum_k a_k x1^k (N) on the stage, a_k in N/m^k; [] = none",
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


class PeriodicErrorConfig(Strict):
    """Interferometer periodic error ``A sin(2 pi x / Lambda + phi)`` of the true position."""

    amplitude_m: float = Field(0.0, ge=0, le=1e-6, description="A; 0 = none")
    period_m: float = Field(
        316.5e-9, gt=0, le=1e-3, description="Lambda; lambda/2 of a He-Ne laser by default"
    )
    phase_rad: float = 0.0


class SensorExtensions(Strict):
    """Sensor options beyond white noise; mixed into ``SensorConfig``."""

    correlation_time_s: float = Field(
        0.0,
        ge=0,
        le=1e3,
        description="first-order Gauss-Markov noise of the same sigma; 0 = white",
    )
    periodic_error: PeriodicErrorConfig = PeriodicErrorConfig()


class DobNominalConfig(Strict):
    """The DOB's nominal model P_n of Eq. (32): a parameter set (default: the design
    model) whose mass, damping, stiffness and input gain ``k_m k_r`` the scales multiply."""

    parameters: Literal["table1", "table10"] | None = None
    mass_scale: Scale = 1.0
    damping_scale: Annotated[float, Field(ge=0, le=1e3)] = 1.0
    stiffness_scale: Scale = 1.0
    gain_scale: Scale = 1.0

    def resolve(self, design: PlantParameters) -> PlantParameters:
        """P_n's parameters; ``design`` itself (the same object) when nothing is changed."""
        base = PARAMETER_SETS[self.parameters] if self.parameters is not None else design
        scales = (self.mass_scale, self.damping_scale, self.stiffness_scale, self.gain_scale)
        if all(s == 1.0 for s in scales):
            return base
        return base.model_copy(
            update={
                "mass_kg": base.mass_kg * self.mass_scale,
                "damping_N_s_per_m": base.damping_N_s_per_m * self.damping_scale,
                "stiffness_N_per_m": base.stiffness_N_per_m * self.stiffness_scale,
                "motor_constant_N_per_A": base.motor_constant_N_per_A * self.gain_scale,
            }
        )


class DobExtensions(Strict):
    """DOB options; mixed into ``DobConfig``."""

    nominal: DobNominalConfig = DobNominalConfig()


__all__ = [
    "ActuatorConfig",
    "DobExtensions",
    "DobNominalConfig",
    "LugreConfig",
    "PeriodicErrorConfig",
    "PlantExtensions",
    "SensorExtensions",
    "TwoMassConfig",
]
