"""Kernel functions written next to their schema, compiled by numba only when the engine loads.

A law's or feature's update step lives in the module that documents it (``control/laws/*``,
``control/features.py``), and so do the friction of Eq. (3) (``models/friction.py``) and
the machine extensions (``models/lugre.py``, ``actuator.py``, ``structure.py``,
``sensor.py``, ``position_force.py``), but the configuration imports those modules and
must not import numba. :func:`kernel_function` therefore only records the function; a
numba module (the engine, :mod:`npmdm_cli.engine.loop`, and the compiled plant models) calls
:func:`compile_kernel_functions` before it compiles its own functions, which replaces every
recorded function by its ``numba.njit`` compilation: in its module, and in every module that
had already imported it by name. The loop thus calls compiled code and a config validation
never pays for numba.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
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


# the first compile: announced once, timed, and left out of the progress ETA

#: Seconds a cold compile of the kernel takes on the 2-core development machine when it is
#: quiet (``benchmarks/first_run.py``, docs/speed.md), the estimate until this machine has
#: measured its own.
DEFAULT_COMPILE_S = 3.0
#: Where the last measured compile time is kept (under the user's npmdm cache folder).
COMPILE_RECORD = "compile-seconds.json"

_WATCH: dict[str, Any] = {
    "registered": False,
    "announced": False,
    "depth": 0,  # nesting of numba compiles of npmdm functions (callees compile inside)
    "since": None,  # monotonic start of the outermost compile in progress
    "total": 0.0,  # seconds of finished outermost compiles in this process
    "ended": None,  # monotonic end of the last outermost compile
}


def compile_seconds() -> float:
    """Seconds this process has spent compiling npmdm's kernel functions (so far, live)."""
    since = _WATCH["since"]
    live = time.monotonic() - since if since is not None else 0.0
    return _WATCH["total"] + live


def last_compile_end() -> float | None:
    """``time.monotonic()`` when the last kernel compile of this process ended (None: none
    has, or one is in progress)."""
    return None if _WATCH["since"] is not None else _WATCH["ended"]


def estimated_compile_s() -> tuple[float, str]:
    """The expected seconds of a cold kernel compile and where the figure comes from.

    The compile time of the last process that compiled the kernel on this machine (stored
    in the npmdm cache folder, :data:`COMPILE_RECORD`), else :data:`DEFAULT_COMPILE_S`.
    """
    path = _record_path()
    if path is not None:
        try:
            return float(json.loads(path.read_text())["seconds"]), "measured"
        except (OSError, ValueError, KeyError, TypeError):
            pass
    return DEFAULT_COMPILE_S, "default"


def _announcing() -> bool:
    """True while a progress display is active (:mod:`npmdm_cli.progress` sets the count).

    Read from the loaded module rather than imported: the two are siblings of the lowest
    layer, and a process that never showed a display has not loaded it.
    """
    shown = sys.modules.get("npmdm_cli.progress")
    return shown is not None and getattr(shown, "ANNOUNCING", [0])[0] > 0


def watch_compiles() -> None:
    """Listen to numba's compile events (idempotent; the engine calls it when it loads).

    A compile fires only on a cache miss (numba loads cached code without one), so the
    announcement appears exactly when the kernel is compiled: a cold or stale cache.
    """
    if _WATCH["registered"]:
        return
    from numba.core import event

    class _Listener(event.Listener):
        def on_start(self, ev: Any) -> None:
            if not _ours(ev):
                return
            _WATCH["depth"] += 1
            if _WATCH["depth"] > 1:
                return
            _WATCH["since"] = time.monotonic()
            if _announcing() and not _WATCH["announced"]:
                _WATCH["announced"] = True
                seconds, _ = estimated_compile_s()
                print(
                    f"compiling the simulation kernel (one time, about {seconds:.0f} s)",
                    file=sys.stderr,
                    flush=True,
                )

        def on_end(self, ev: Any) -> None:
            if not _ours(ev) or _WATCH["depth"] == 0:
                return
            _WATCH["depth"] -= 1
            if _WATCH["depth"] > 0 or _WATCH["since"] is None:
                return
            _WATCH["ended"] = time.monotonic()
            took = _WATCH["ended"] - _WATCH["since"]
            _WATCH["total"] += took
            _WATCH["since"] = None
            if took >= 1.0:  # a kernel, not a small helper compiled later
                _store(_WATCH["total"])  # all this process compiled: the next estimate

    event.register("numba:compile", _Listener())
    _WATCH["registered"] = True


def _ours(ev: Any) -> bool:
    """True for a compile of the simulation kernel (the engine's functions and their callees
    compile inside it), not for a helper such as the friction of a trace."""
    data = ev.data or {}
    fn = getattr(data.get("dispatcher"), "py_func", None)
    return getattr(fn, "__module__", "").startswith("npmdm_cli.engine.")


def _record_path() -> Path | None:
    """:data:`COMPILE_RECORD` in ``fingerprint.cache_root()`` (the same rule, restated: the
    two modules are siblings)."""
    try:
        root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "npmdm"
    except RuntimeError:  # no home directory
        return None
    return root / COMPILE_RECORD


def _store(seconds: float) -> None:
    path = _record_path()
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"seconds": round(seconds, 1)}))
        os.replace(tmp, path)
    except OSError:  # an unwritable cache: the next estimate is the default
        pass
