"""npmdm: simulation and comparison of adaptive controllers for the NPMDM vertical axis.

Reproduces, in simulation, the master thesis "Application of Derivative-Free Adaptive
Control to a Nanopositioning Machine" (equation, table and figure numbers in docstrings
are the thesis's).

As a library (:mod:`npmdm_cli.api`, loaded on first use so ``import npmdm_cli`` stays cheap)::

    import npmdm_cli as npmdm

    runs = npmdm.run("configs/sine_sweep.yaml", overrides={"duration_s": 2})
    npmdm.load("results/sine_sweep"), npmdm.presets(), npmdm.reproduce(tables=[2])
    npmdm.tune("configs/tune/dfmrac_machine.yaml")

Invalid input raises :class:`npmdm_cli.api.NpmdmError` with the command line's message.
"""

import os as _os

# prepare() does LAPACK on 2x2..10x10 matrices: BLAS threads only add wake-up and waiting
# and oversubscribe the cores the numba threads use (benchmarks/results.md: a sweep takes
# 6.0 s instead of 10.1 s). Set before numpy is imported; a user's own setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")

from npmdm_cli.fingerprint import cache_root as _cache_root  # noqa: E402 (standard library only)
from npmdm_cli.fingerprint import source_hash as _source_hash  # noqa: E402


def _numba_cache_dir() -> None:
    """Give each version of the compiled sources its own numba cache directory.

    numba's cache only watches the file of the jitted function, not the njit functions it
    inlines from other files (models/, control/), so an edit there would load stale
    machine code. Keyed on those sources, a changed file gets a fresh cache. A user's own
    NUMBA_CACHE_DIR wins; an unwritable home leaves numba's default.
    """
    if "NUMBA_CACHE_DIR" in _os.environ:
        return
    # every file that holds, inlines or compiles jitted code: util.jit, models, control, engine
    digest = _source_hash("util", "models", "control", "engine", length=12)
    base = _cache_root()
    if base is None:
        return
    target = base / f"numba-{digest}"
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError:
        return
    _os.environ["NUMBA_CACHE_DIR"] = str(target)


_numba_cache_dir()

from npmdm_cli.fingerprint import __version__  # noqa: E402

#: The API (:mod:`npmdm_cli.api`), imported on first attribute access.
_API = ("NpmdmError", "load", "presets", "reproduce", "run", "tune")
__all__ = [*_API, "__version__"]


def __getattr__(name: str):
    if name in _API:
        from npmdm_cli import api

        return getattr(api, name)
    raise AttributeError(f"module 'npmdm_cli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})
