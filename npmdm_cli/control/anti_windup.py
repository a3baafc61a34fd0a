"""Anti-windup of the nominal integrator ``x_I`` (Eq. 8): clamping and back-calculation.

The thesis has none: its integral state is the forward-Euler sum
``x_I[k+1] = x_I[k] + Ts e_k`` (Simulink's discrete integrator), whatever the actuator
limits do to ``u``. ``u_n`` holds ``k_I x_I`` (Eq. 11-12; ``k_I = -k~_I`` of Eq. 17), so
while the limits clip ``u`` the integrator keeps winding up, and the error must change sign
for a while before ``u`` leaves the limit. With ``u_c`` the commanded control before the
limits (``u_n - u_ad - u_dob``, Eq. 31-34) and ``u = sat(u_c)``:

* ``none`` (code 0): ``x_I[k+1] = x_I[k] + Ts e_k``, the thesis;
* ``clamp`` (code 1, conditional integration): ``x_I[k+1] = x_I[k]`` while
  ``u != u_c`` and ``(u_c - u) k_I e_k > 0`` (the limit clips ``u`` and the integrator's
  share ``k_I Ts e_k`` of the next ``u_c`` pushes it further past the limit), else as
  ``none``;
* ``back_calculation`` (code 2): ``x_I[k+1] = x_I[k] + Ts (e_k + k_aw (u - u_c))`` with
  ``k_aw = gain / (Ts k_I)``: the integrator takes ``gain`` times the clipped excess
  ``u_c - u`` back out of ``u_c`` per sample (``gain = 1`` removes it in one sample; that
  correction alone is stable for ``0 < gain < 2``). Unclipped, ``u = u_c`` and it is
  ``none``.

Selected per controller by ``anti_windup: {kind, gain}``
(:class:`npmdm_cli.control.laws.options.AntiWindup`). Numba-free; the two functions are
compiled into the kernel (:mod:`npmdm_cli.engine.loop`).

References: Åström & Hägglund, *Advanced PID Control* (2006), Ch. 3 (integrator windup).
"""

from __future__ import annotations

from npmdm_cli.util.jit import kernel_function

__all__ = [
    "ANTI_WINDUP_KINDS",
    "BACK_CALCULATION",
    "CLAMP",
    "NONE",
    "back_calculation_gain",
    "integrate",
]

NONE = 0
CLAMP = 1
BACK_CALCULATION = 2
#: Config names of the kinds and their kernel codes (``anti_windup.kind``).
ANTI_WINDUP_KINDS: dict[str, int] = {
    "none": NONE,
    "clamp": CLAMP,
    "back_calculation": BACK_CALCULATION,
}


@kernel_function
def back_calculation_gain(gain, ts, k_i_tilde):
    """``k_aw = gain / (Ts k_I) = -gain / (Ts k~_I)``; 0 without an integral gain."""
    if k_i_tilde == 0.0:
        return 0.0
    return -gain / (ts * k_i_tilde)


@kernel_function
def integrate(xi, e, ts, u, u_c, kind, k_i_tilde, k_aw):
    """``x_I[k+1]`` from ``x_I[k] = xi``, ``e_k``, the applied ``u`` and commanded ``u_c``.

    ``kind`` is a code of :data:`ANTI_WINDUP_KINDS` (the caller rejects others);
    ``k_i_tilde`` is ``k~_I`` of Eq. (17) and ``k_aw`` :func:`back_calculation_gain`'s.
    """
    if kind == CLAMP:
        if u != u_c and (u_c - u) * k_i_tilde * e < 0.0:
            return xi
        return xi + ts * e
    if kind == BACK_CALCULATION:
        return xi + ts * (e + k_aw * (u - u_c))
    return xi + ts * e
