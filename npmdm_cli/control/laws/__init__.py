"""The adaptive laws: one module each, registered here.

=================  ====  ==================================================  ==============
law                code  update                                              module
=================  ====  ==================================================  ==============
none               0     ``u_ad = 0`` (PI-SFC, Eq. 12/31)                    ``none``
integral           1     ``W_dot = Gamma phi s`` (Eq. 62, 86)                ``integral``
derivative_free    2     ``W = Omega_1 W(t - tau) + K phi s`` (Eq. 102-104)  ``derivative_free``
sigma              3     ``W_dot = Gamma (phi s - sigma W)``                 ``sigma``
e_mod              4     ``W_dot = Gamma (phi s - mu |s| W)``                ``e_mod``
projection         5     ``W_dot = Proj(W, Gamma phi s)``                    ``projection``
dead_zone          6     ``W_dot = Gamma phi s`` only while ``|s| > e0``      ``dead_zone``
=================  ====  ==================================================  ==============

:data:`MODULES` is the one list of laws: the config union, :data:`LAWS`, the run record's
law fields, the table above (checked by a test) and the tests' references are built from it
or checked against it.

Adding a law touches three places in the package: its module (``NAME``, ``CODE``,
``ROBUST`` (True: its branch is compiled only into the full loop,
:mod:`npmdm_cli.engine.plan`), the ``Config`` schema with only its parameters in
``KERNEL_PARAMS``, the ``@kernel_function`` step, the docstring with equations and
references), its line in :data:`MODULES` below, and its branch in
:func:`npmdm_cli.engine.loop.compiled_loop`; and its branch in the tests'
references, the pure-Python twin and the ``solve_ivp`` loop.
``tests/unit/control/test_law_registry.py`` fails when a registered law has no kernel
branch or a parameter that changes nothing, ``tests/benchmarks/test_bench.py`` when the
twin does not follow it bit for bit, ``tests/benchmarks/test_solve_ivp_loop.py`` when the
``solve_ivp`` loop does not say what it models.
"""

from __future__ import annotations

from types import ModuleType
from typing import Annotated, Any, Literal, Union

from pydantic import Discriminator, Tag, model_validator

from npmdm_cli.control.laws import (
    dead_zone,
    derivative_free,
    e_mod,
    integral,
    none,
    projection,
    sigma,
)
from npmdm_cli.control.laws.base import LawConfig
from npmdm_cli.control.presets import PRESETS

#: Every law module, in code order.
MODULES: tuple[ModuleType, ...] = (
    none,
    integral,
    derivative_free,
    sigma,
    e_mod,
    projection,
    dead_zone,
)

#: Law name as written in configs -> kernel code.
LAWS: dict[str, int] = {m.NAME: m.CODE for m in MODULES}
LawName = Literal[tuple(LAWS)]  # type: ignore[valid-type]

_UNKNOWN = "<unknown>"


class UnknownLaw(LawConfig):
    """Where a controller with an unknown preset or law is validated, to name the bad key."""

    law: LawName | None = None

    @model_validator(mode="after")
    def _never(self) -> UnknownLaw:  # reached only with a valid preset and law: a bug
        raise ValueError(f"no law module for {self.law!r}")


def law_of(value: Any) -> str:
    """The discriminator: the ``law`` key, else the preset's law (Table 12)."""
    if isinstance(value, dict):
        law = value.get("law")
        if law is None:
            preset = value.get("preset")
            law = PRESETS[preset][0] if isinstance(preset, str) and preset in PRESETS else None
        return law if isinstance(law, str) and law in LAWS else _UNKNOWN
    return getattr(value, "law", None) or _UNKNOWN


#: A controller's configuration: the member of its law's kind, which accepts only that
#: law's parameters.
ControllerConfig = Annotated[
    Union[  # noqa: UP007  (a Union built from the registry)
        tuple(Annotated[m.Config, Tag(m.NAME)] for m in MODULES)
        + (Annotated[UnknownLaw, Tag(_UNKNOWN)],)
    ],
    Discriminator(law_of),
]

#: ``(field, numpy dtype)`` of every law's parameters (the run record's law fields).
LAW_PARAM_FIELDS: tuple[tuple[str, str], ...] = tuple(
    field for m in MODULES for field in m.Config.KERNEL_PARAMS
)
