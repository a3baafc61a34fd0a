"""The ``kernel_function`` mechanism: plain until the engine loads, then compiled everywhere."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]

PROBE = """
import npmdm_cli.config.schema                      # imports friction and features, no numba
import npmdm_cli.control.features as F
import npmdm_cli.models.friction as FR
before = type(F.sign_approx).__name__, type(FR.stribeck_force).__name__
import npmdm_cli.engine.loop                          # compiles the kernel functions
after = type(F.sign_approx).__name__, type(FR.stribeck_force).__name__
print(before, after)
"""


def test_names_imported_before_the_engine_are_rebound_to_the_compiled_functions() -> None:
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert out.stdout.split() == [
        "('function',",
        "'function')",
        "('CPUDispatcher',",
        "'CPUDispatcher')",
    ], out.stdout


def test_compiled_friction_equals_the_plain_function_bit_for_bit() -> None:
    import npmdm_cli.engine.loop  # noqa: F401  (compiles)
    from npmdm_cli.models import friction as FR

    v = np.concatenate([np.linspace(-2e-3, 2e-3, 401), [0.0, 1e-12, -1e-12]])
    for mode in (FR.SIGN_EXACT, FR.SIGN_ATAN):
        compiled = FR.stribeck_force_array(v, 2.5, 4.0, 60.0, 1e-4, 1.2, mode, 100.0)
        plain = np.array(
            [FR.stribeck_force.py_func(x, 2.5, 4.0, 60.0, 1e-4, 1.2, mode, 100.0) for x in v]
        )
        assert np.array_equal(compiled, plain)
    assert math.isinf(FR.friction_slope_at_zero(4.0, 60.0, FR.SIGN_EXACT, 100.0))
