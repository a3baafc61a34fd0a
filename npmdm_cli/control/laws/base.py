"""What every adaptive law's configuration shares: preset, features, gains, friction shape.

Each law module (``control/laws/<law>.py``) subclasses :class:`LawConfig` with its own
``law: Literal[<name>]`` and only its own parameters, listed in ``KERNEL_PARAMS`` as
``(name, numpy dtype)``; :mod:`npmdm_cli.engine.inputs` adds those fields to the per-run
record and :meth:`LawConfig.kernel_params` packs them, so a law's parameters cannot be
forgotten on the way to the kernel.
"""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws.options import ControllerExtensions, ControllerObserver
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.models.parameters import Positive

PresetName = Literal[tuple(PRESETS)]  # type: ignore[valid-type]
FeatureName = Literal[tuple(FEATURES)]  # type: ignore[valid-type]


def one_per_feature(value: object, info: ValidationInfo, what: str) -> object:
    """``value`` unchanged unless it is a single number where a list per feature is due:
    then the error names the preset's features and where to read its values."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        preset = info.data.get("preset")
        features = list(PRESETS[preset][1]) if preset in PRESETS else []
        raise ValueError(
            f"expected a list of {len(features)} {what}, one per feature {features}; "
            f"the preset's: npmdm presets {preset}"
        )
    return value


class LawConfig(ControllerExtensions, ControllerObserver):
    """One controller: a preset (Table 12) with optional overrides of its features and gains."""

    #: ``(field, numpy dtype)`` of the law's own parameters, copied into the run record.
    KERNEL_PARAMS: ClassVar[tuple[tuple[str, str], ...]] = ()

    preset: PresetName
    name: str | None = Field(None, description="label in runs.csv; default the preset name")
    features: list[FeatureName] | None = None
    gains: list[Positive] | None = Field(
        None,
        description="Gamma or K diagonal, one per feature; the preset's: npmdm presets NAME",
    )
    initial_weights: list[float] | None = None
    sign: Literal["atan", "exact"] | None = Field(None, description="default: the plant's")
    k_atg: Positive | None = None
    stribeck_velocity_m_per_s: Positive | None = Field(None, description="default: design model's")
    shape_factor: Positive | None = None

    @property
    def label(self) -> str:
        return self.name or self.preset

    def omega_override(self) -> tuple[float, ...] | None:
        """``Omega_1`` given in the config (only the derivative-free law has one)."""
        return None

    def law_features_gains(
        self,
    ) -> tuple[str, tuple[str, ...], tuple[float, ...], tuple[float, ...]]:
        """Resolved ``(law, features, gains, omega)`` after overrides."""
        _, feats, gains, omega = PRESETS[self.preset]
        feats = tuple(self.features) if self.features is not None else feats
        gains = tuple(self.gains) if self.gains is not None else gains
        given = self.omega_override()
        if given is not None:
            omega = given
        elif omega is None:
            omega = (0.0,) * len(feats)
        return self.law, feats, gains, omega  # type: ignore[attr-defined]

    def kernel_params(self) -> dict[str, float | int]:
        """The law's own parameters by record field name (``KERNEL_PARAMS``)."""
        return {name: getattr(self, name) for name, _ in self.KERNEL_PARAMS}

    @field_validator("gains", mode="before")
    @classmethod
    def _gains_list(cls, value: object, info: ValidationInfo) -> object:
        """A single number is a likely slip: name the list the preset expects."""
        return one_per_feature(value, info, "gains")

    @model_validator(mode="after")
    def _shapes(self) -> LawConfig:
        law, feats, gains, _ = self.law_features_gains()
        if law != "none" and not feats:
            raise ValueError(f"law {law!r} needs at least one feature")
        if law != "none" and len(gains) != len(feats):
            raise ValueError(
                f"gains: {len(gains)} values for {len(feats)} features {list(feats)} "
                f"(npmdm presets {self.preset})"
            )
        if self.initial_weights is not None and len(self.initial_weights) != len(feats):
            raise ValueError(
                f"initial_weights: {len(self.initial_weights)} values for {len(feats)} features"
            )
        return self
