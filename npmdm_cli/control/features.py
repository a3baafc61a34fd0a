"""Regressor features ``phi_i`` of ``u_ad = W^T phi``: names, kernel codes and values.

Every adaptive controller of the thesis is ``u_ad = W^T phi`` (Eq. 50, 78, 100, 135, 180);
the presets differ in which of these entries ``phi`` holds:

=========  ====  =====================================================================
name       code  entry
=========  ====  =====================================================================
x1         0     measured position ``y`` (Eq. 39)
x2         1     estimated velocity ``v`` of the differentiator, Eq. (4) (Eq. 39)
one        2     the constant 1 (Eq. 39)
beta4      3     ``(1 - exp(-|v/v_s|^delta)) sign(v)``, Coulomb part of Eq. (3) (Eq. 46)
beta5      4     ``exp(-|v/v_s|^delta) sign(v)``, Stribeck part (Eq. 47)
x1_sq      5     ``y^2`` (Taylor regressor, Eq. 187)
x2_sq      6     ``v^2`` (Eq. 187)
x1_x2      7     ``y v`` (Eq. 187)
u_n        8     nominal control ``u_n`` (unknown input matrix, Eq. 77, 94)
x_i        9     integral state ``x_I``, third entry of ``x~`` (Eq. 135)
r          10    reference ``r`` of ``Y~ = [r, r_dot, r_ddot]`` (Eq. 184)
r_dot      11    ``r_dot`` (Eq. 184)
r_ddot     12    ``r_ddot`` (Eq. 184)
=========  ====  =====================================================================

``sign`` is exact or ``(2/pi) atan(k_atg v)`` (Section 1.4.2). :func:`value` is the kernel's
dispatch; an unknown code gives NaN. The kernel turns a code outside ``0 .. N_FEATURES - 1``
(:func:`known`) into ``STATUS_BAD_CODE`` before its first sample.
"""

from __future__ import annotations

import math

from npmdm_cli.models.friction import sign_approx, stribeck_shape
from npmdm_cli.util.jit import kernel_function

#: Feature names as written in configs -> kernel code (the table above).
FEATURES: dict[str, int] = {
    name: code
    for code, name in enumerate(
        (
            "x1",
            "x2",
            "one",
            "beta4",
            "beta5",
            "x1_sq",
            "x2_sq",
            "x1_x2",
            "u_n",
            "x_i",
            "r",
            "r_dot",
            "r_ddot",
        )
    )
}
(F_X1, F_X2, F_ONE, F_BETA4, F_BETA5, F_X1SQ, F_X2SQ, F_X1X2, F_UN, F_XI, F_R, F_RD, F_RDD) = (
    FEATURES.values()
)
#: Codes ``0 .. N_FEATURES - 1`` each have a branch in :func:`value`.
N_FEATURES = len(FEATURES)


@kernel_function
def known(codes):
    """True if every code of ``codes`` has a branch in :func:`value` (else its NaN)."""
    for i in range(codes.shape[0]):
        if codes[i] < 0 or codes[i] >= N_FEATURES:
            return False
    return True


@kernel_function
def value(code, y, v, xi, un, r, rd, rdd, vs, delta, katg, sign_mode):
    """One regressor entry ``phi_i`` (Eq. 39, 46-47, 77, 135, 184, 187); NaN if unknown."""
    if code == F_X1:
        return y
    if code == F_X2:
        return v
    if code == F_ONE:
        return 1.0
    if code == F_BETA4:
        return (1.0 - stribeck_shape(v, vs, delta)) * sign_approx(v, sign_mode, katg)
    if code == F_BETA5:
        return stribeck_shape(v, vs, delta) * sign_approx(v, sign_mode, katg)
    if code == F_X1SQ:
        return y * y
    if code == F_X2SQ:
        return v * v
    if code == F_X1X2:
        return y * v
    if code == F_UN:
        return un
    if code == F_XI:
        return xi
    if code == F_R:
        return r
    if code == F_RD:
        return rd
    if code == F_RDD:
        return rdd
    return math.nan
