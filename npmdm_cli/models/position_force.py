"""A position-dependent force on the stage: a polynomial in x (not in the thesis).

``F_x(x) = a_0 + a_1 x + a_2 x^2 + ... + a_n x^n`` (N), coefficient ``a_k`` in N/m^k, acting
on the actuated body in the +x direction (like ``plant.external_force_N``): a cable or a
flexure of stiffness ``k_c`` is ``a_1 = -k_c``; a weight-compensation spring that is not
linear over the stroke gives ``a_2, a_3``. Evaluated by Horner's rule.

Why it could or could not produce the machine's signatures (the errors of the thesis's
Tables 4-9, Chapter 5): a linear term k_x x has the right shape
(signature b, ``e ~ omega^2`` under the DOB) but k_x = 3000 N/m gives c = 3.3-4.0e-7 s^2,
400x short of the machine's 1.4e-4; matching c would need k_x ~ 1e6 N/m (the model already
has a 350 N/m spring), which only the pre-sliding bristle spring of LuGre
(:mod:`npmdm_cli.models.lugre`) reaches. So: no to (a), (c), (e); the shape of (b); (d) only
as that bristle spring.
"""

from __future__ import annotations

import numpy as np

from npmdm_cli.util.jit import kernel_function

#: Highest degree the kernel carries (coefficients a_0 ... a_5).
MAX_DEGREE = 5


@kernel_function(inline=False)
def polynomial_force(x: float, coeffs: np.ndarray, start: int, n_coeffs: int) -> float:
    """``sum_k coeffs[start + k] x^k`` for ``k < n_coeffs`` by Horner's rule (N)."""
    f = 0.0
    for k in range(n_coeffs - 1, -1, -1):
        f = f * x + coeffs[start + k]
    return f


__all__ = ["MAX_DEGREE", "polynomial_force"]
