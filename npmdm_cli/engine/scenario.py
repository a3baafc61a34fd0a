"""The kernel side of a robustness scenario: scheduled plant-parameter changes.

:func:`apply_events` runs at the top of every sample of :func:`npmdm_cli.engine.loop.simulate`
when the run has events (:class:`npmdm_cli.engine.inputs.Scenario`); it writes the kernel's
own copies of ``pp`` (layout ``models.plant_setup.P_*``) and ``pe`` (``models.extended_plant.E_*``),
so the plant integrated over ``[t_k, t_k + Ts]`` (Eq. 1-3, or the extended plant) has the
parameters scheduled for ``t_k``: piecewise constant per sample, a linear ramp sampled at
the controller's rate. The controller never reads ``pp``: its design stays nominal.
"""

from __future__ import annotations

from numba import njit

__all__ = ["apply_events", "scheduled_value"]


@njit(cache=True, error_model="numpy")
def scheduled_value(k, k0, n_ramp, v0, v1):
    """The value of one event at sample ``k >= k0``: the ramp ``v0 -> v1`` over ``n_ramp``."""
    if k - k0 >= n_ramp:
        return v1
    return v0 + (v1 - v0) * ((k - k0) / n_ramp)


@njit(cache=True, error_model="numpy")
def apply_events(pp, pe, sc, k):
    """Set the parameters of every event active at sample ``k`` (from ``k0`` to its end).

    An event writes only while it is active (``k0 <= k <= k0 + n_ramp``), so a later event
    on the same parameter takes over from the value the earlier one left.
    """
    for i in range(sc.idx.shape[0]):
        k0 = sc.k0[i]
        if k < k0 or k > k0 + sc.n_ramp[i]:
            continue
        val = scheduled_value(k, k0, sc.n_ramp[i], sc.v0[i], sc.v1[i])
        if sc.vec[i] == 0:
            pp[sc.idx[i]] = val
        else:
            pe[sc.idx[i]] = val
