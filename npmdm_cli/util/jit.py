"""Kernel functions written next to their schema, compiled by numba only when the engine loads.

A law's or feature's update step lives in the module that documents it (``control/laws/*``,
``control/features.py``), and so do the friction of Eq. (3) (``models/friction.py``), but
the configuration imports those modules and must not import numba. :func:`kernel_function`
therefore only records the function; a numba module (the engine,
:mod:`npmdm_cli.engine.loop`, and the compiled plant models) calls
:func:`compile_kernel_functions` before it compiles its own functions, which replaces every
recorded function by its ``numba.njit`` compilation: in its module, and in every module that
had already imported it by name. The loop thus calls compiled code and a config validation
never pays for numba.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar, overload

F = TypeVar("F", bound=Callable[..., Any])

#: Functions waiting for :func:`compile_kernel_functions`, in definition order.
KERNEL_FUNCTIONS: list[Callable[..., Any]] = []
#: The recorded functions compiled as functions of their own (``inline=False``).
NOT_INLINED: set[Callable[..., Any]] = set()
#: Each recorded function's compilation, once :func:`compile_kernel_functions` has run.
COMPILED: dict[Callable[..., Any], Any] = {}
#: ``(inlined, standalone)`` numba decorators once the first compilation ran: a kernel
#: function defined later (its module imported after the engine) is compiled at once.
_JITS: list[Callable[[Callable[..., Any]], Any]] = []


@overload
def kernel_function(fn: F) -> F: ...
@overload
def kernel_function(*, inline: bool = True) -> Callable[[F], F]: ...


def kernel_function(fn=None, *, inline=True):
    """Mark ``fn`` as compiled into the kernel (it stays a plain function until then).

    Used bare (``@kernel_function``) the function is inlined into its numba callers
    (``njit(inline="always")``); ``@kernel_function(inline=False)`` compiles it as a
    function of its own (``njit``), for the larger steps called from several places.
    """

    def record(f: F) -> F:
        KERNEL_FUNCTIONS.append(f)
        if not inline:
            NOT_INLINED.add(f)
        if _JITS:  # the engine is loaded: compile now
            COMPILED[f] = _JITS[0 if inline else 1](f)
            return COMPILED[f]
        return f

    return record if fn is None else record(fn)


def compile_kernel_functions(jit: Callable[[Callable[..., Any]], Any] | None = None) -> None:
    """Replace every recorded function by its compilation, wherever it is bound (idempotent).

    ``jit`` compiles the inlined functions (default ``numba.njit(cache=True,
    inline="always")``; the first call's choice holds); the ``inline=False`` ones get
    ``numba.njit(cache=True, error_model="numpy")`` (no ZeroDivisionError branch per float
    division; a zero divisor gives inf/NaN, which the kernel reports as non-finite). A
    function recorded after this call is compiled at once. Every module that imported a
    recorded function by name (``from ... import f``) is rebound too, so a numba function
    calling ``f`` finds the compiled one.
    """
    import numba

    if not _JITS:
        _JITS[:] = [
            jit or numba.njit(cache=True, inline="always"),
            numba.njit(cache=True, error_model="numpy"),
        ]
    inlined, standalone = _JITS
    fresh = [fn for fn in KERNEL_FUNCTIONS if fn not in COMPILED]
    for fn in fresh:
        COMPILED[fn] = (standalone if fn in NOT_INLINED else inlined)(fn)
    if not fresh:
        return
    originals = {id(fn): fn for fn in COMPILED}
    for module in list(sys.modules.values()):
        if type(module) is not ModuleType:  # lazy or proxy modules: never force a load
            continue
        names = vars(module)
        for name, value in list(names.items()):
            if id(value) in originals and originals[id(value)] is value:
                names[name] = COMPILED[value]
