"""Kernel functions written next to their schema, compiled by numba only when the engine loads.

A law's or feature's update step lives in the module that documents it (``control/laws/*``,
``control/features.py``), but the configuration imports those modules and must not import
numba. :func:`kernel_function` therefore only records the function; the engine
(:mod:`npmdm_cli.engine.loop`) replaces every recorded function in its module by its
``numba.njit`` compilation before it compiles the loop, so the loop calls compiled code and
a config validation never pays for numba.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

#: Functions waiting for :func:`compile_kernel_functions`, in definition order.
KERNEL_FUNCTIONS: list[Callable[..., Any]] = []


def kernel_function(fn: F) -> F:
    """Mark ``fn`` as compiled into the kernel (it stays a plain function until then)."""
    KERNEL_FUNCTIONS.append(fn)
    return fn


def compile_kernel_functions(jit: Callable[[Callable[..., Any]], Any]) -> None:
    """Replace every recorded function in its module by ``jit(fn)`` (idempotent)."""
    import sys

    for fn in KERNEL_FUNCTIONS:
        module = sys.modules[fn.__module__]
        if getattr(module, fn.__name__) is fn:
            setattr(module, fn.__name__, jit(fn))
