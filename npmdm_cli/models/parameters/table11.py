"""Thesis Table 11: the LQR weights of Eq. (18)-(19) for the PI-SFC design (Section 1.4.4).

The weights were "studied and proposed before for this plant in [19]":
``Q = diag(1e8, 1e3, 4e13)`` on ``[x1, x2, x_i]`` and ``R = 10``.
"""

from __future__ import annotations

#: Table 11: diagonal of Q in Eq. (18), on ``[x1, x2, x_i]``.
TABLE11_Q_LQR: tuple[float, float, float] = (1e8, 1e3, 4e13)
#: Table 11: R of Eq. (18).
TABLE11_R_LQR: float = 10.0
