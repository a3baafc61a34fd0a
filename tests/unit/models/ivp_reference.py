"""solve_ivp references of the sampled plant, shared by the model tests.

The kernel holds ``u`` over each sample (ZOH) and integrates the plant between samples;
:func:`zoh_solve_ivp` does the same with :func:`scipy.integrate.solve_ivp`, one sample at a
time, restarting from the state it reached.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def zoh_solve_ivp(rhs, u, s0, dt: float, method: str, rtol: float, atol: float) -> np.ndarray:
    """States at every sample (``len(u) + 1`` rows) of ``s' = rhs(s, u_k)`` with ``u`` held."""
    s = np.array(s0, dtype=float)
    out = [s.copy()]
    for uk in u:
        sol = solve_ivp(
            lambda t, y, uk=uk: rhs(y, uk), (0.0, dt), s, method=method, rtol=rtol, atol=atol
        )
        s = sol.y[:, -1]
        out.append(s.copy())
    return np.array(out)
