"""Named parameter sets of the NPMDM vertical axis, one module per thesis table.

* :mod:`.table1`: Table 1, the nominal design model;
* :mod:`.table10`: Table 10, the simulated ("true") plant;
* :mod:`.table11`: Table 11, the LQR weights of Eq. (18)-(19).

(The adaptive gains of Table 12 are the controller presets, :mod:`npmdm_cli.control.presets`.)
Each set is data, cited to the table it comes from; units are carried in the field
names. The *design* model (what the controller designer believes) defaults to
``table1``; the *true* plant that is simulated defaults to ``table10``.
:func:`parameter_set` looks a set up by name, with "did you mean" for a typo.
"""

from __future__ import annotations

import difflib
import re
import typing

from pydantic import BaseModel, ConfigDict, Field, model_validator

# The table modules are data only (they import nothing of this package: no circle).
from npmdm_cli.models.parameters import table1, table10

#: A number with a unit after it (``1mm``, ``5 s``, ``2kHz``): the config takes plain numbers.
_WITH_UNIT = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*[A-Za-zµ%/]+\s*$")


def _has_bool(value: object) -> bool:
    """``value`` is a bool, or a list/tuple holding one (``gains: [true, 1]``)."""
    if isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and any(isinstance(v, bool) for v in value)


def _takes_bool(annotation: object) -> bool:
    return annotation is bool or any(_takes_bool(a) for a in typing.get_args(annotation))


def _has_str(value: object) -> bool:
    """``value`` is a string, or a list/tuple holding one (``gains: ["1e3", 1]``)."""
    if isinstance(value, str):
        return True
    return isinstance(value, (list, tuple)) and any(isinstance(v, str) for v in value)


def _takes_container(annotation: object) -> bool:
    if typing.get_origin(annotation) in (list, tuple, dict):
        return True
    return any(_takes_container(a) for a in typing.get_args(annotation))


def _takes_str(annotation: object) -> bool:
    if annotation is str or annotation is typing.Any:
        return True
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return True  # nested models (controllers given by name) validate their own input
    if typing.get_origin(annotation) is typing.Literal:
        return True
    return any(_takes_str(a) for a in typing.get_args(annotation))


#: Field types shared by every config model (``gt=0`` and ``ge=0`` floats).
Positive = typing.Annotated[float, Field(gt=0)]
NonNegative = typing.Annotated[float, Field(ge=0)]


class Strict(BaseModel):
    """Base of every config model: unknown keys are errors, models are immutable.

    Numbers must be finite, ``true``/``false`` are only accepted by boolean keys and strings
    only by keys that take names (pydantic's lax mode would read ``duration_s: true`` as 1.0,
    ``feedforward: "NO"`` as false and a quoted ``"1e-6"`` as a number).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_unless_bool(cls, data: object) -> object:
        if isinstance(data, dict):
            for name, value in data.items():
                field = cls.model_fields.get(name) if isinstance(name, str) else None
                if field is None:
                    continue
                if _has_bool(value) and not _takes_bool(field.annotation):
                    raise ValueError(f"{name}: true/false is not valid here")
                stray = (
                    _has_str(value)
                    and not _takes_str(field.annotation)
                    and not (isinstance(value, str) and _takes_container(field.annotation))
                )  # a plain string for a list is pydantic's to report ("valid tuple")
                if stray:
                    # the loader keeps 'NO', 'off' and quoted "1e-6" strings: never numbers
                    what = (
                        "a valid boolean (true or false)"
                        if _takes_bool(field.annotation)
                        else "a valid number"
                    )
                    hint = (
                        "; write a plain number in the unit the key's name ends with "
                        "(amplitude_m: 1e-3 for 1 mm)"
                        if isinstance(value, str) and _WITH_UNIT.match(value)
                        else ""
                    )
                    raise ValueError(f"{name}: expected {what}, got a string{hint}")
        return data


class StribeckFriction(Strict):
    """Static friction with the Stribeck effect, Eq. (3).

    ``F_r = [F_c + (F_s - F_c) exp(-|v/v_s|^delta)] sign(v) + sigma v``.
    """

    coulomb_N: float = Field(0.0, ge=0, description="Coulomb friction force F_c")
    static_N: float = Field(0.0, ge=0, description="maximum static friction force F_s")
    viscous_N_s_per_m: float = Field(0.0, ge=0, description="viscous friction coefficient sigma")
    stribeck_velocity_m_per_s: float = Field(
        0.2, gt=0, description="Stribeck velocity v_s (Table 10 prints 0.2, see notes)"
    )
    shape_factor: float = Field(0.2, gt=0, description="Stribeck shape factor delta")


class PlantParameters(Strict):
    """Mass-spring-damper parameters of Eq. (1)-(2) with the friction of Eq. (3)."""

    mass_kg: float = Field(gt=0, description="mass and objective m")
    stiffness_N_per_m: float = Field(gt=0, description="spring stiffness c")
    damping_N_s_per_m: float = Field(ge=0, description="damping constant d")
    motor_constant_N_per_A: float = Field(gt=0, description="motor constant k_m")
    resistance_coefficient: float = Field(gt=0, description="electrical resistance coefficient k_r")
    friction: StribeckFriction = StribeckFriction()

    @property
    def input_gain(self) -> float:
        """``b = k_m k_r / m``, the (2,1) entry of B in Eq. (2a)."""
        return self.motor_constant_N_per_A * self.resistance_coefficient / self.mass_kg


#: Table 1, the nominal design model (:mod:`.table1`).
TABLE1 = PlantParameters(**table1.VALUES)
#: Table 10, the simulated plant (:mod:`.table10`).
TABLE10 = PlantParameters(**table10.VALUES)

#: The plant parameter sets by name, as a config's ``parameters:`` key gives them.
PARAMETER_SETS: dict[str, PlantParameters] = {"table1": TABLE1, "table10": TABLE10}
#: A config's ``parameters:`` key: the name of one of :data:`PARAMETER_SETS`.
ParameterSetName = typing.Literal["table1", "table10"]

__all__ = [
    "PARAMETER_SETS",
    "ParameterSetName",
    "TABLE1",
    "TABLE10",
    "PlantParameters",
    "Strict",
    "StribeckFriction",
    "parameter_set",
]


def parameter_set(name: str) -> PlantParameters:
    """The plant parameter set called ``name``.

    Parameters
    ----------
    name : str
        ``"table1"`` or ``"table10"`` (the keys of :data:`PARAMETER_SETS`).

    Returns
    -------
    PlantParameters
        The set (immutable).

    Raises
    ------
    KeyError
        For an unknown name, with the closest known one ("did you mean") and the list.

    Examples
    --------
    >>> parameter_set("table10").mass_kg
    1.7
    >>> parameter_set("tabel10")
    Traceback (most recent call last):
    KeyError: "unknown parameter set 'tabel10' (did you mean 'table10'?); known: table1, table10"
    """
    try:
        return PARAMETER_SETS[name]
    except KeyError:
        close = difflib.get_close_matches(str(name), PARAMETER_SETS, n=1, cutoff=0.6)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        known = ", ".join(PARAMETER_SETS)
        raise KeyError(f"unknown parameter set {name!r}{hint}; known: {known}") from None
