"""Controller presets: every variant is a choice of regressor features and an adaptive law.

All adaptive controllers of the thesis share ``u_ad = W^T phi`` (Eq. 50, 78, 100, 135, 180)
driven by ``s = e^T P B~`` with ``e = x~ - x_m`` (Eq. 53); they differ only in the features
``phi`` and the update law. The kernel implements the features and laws once; this module
names them and holds the gains of Table 12.

Laws
----
The update laws are the registry :data:`npmdm_cli.control.laws.MODULES`, one module each
with its equations, discretisation and references; its package docstring tables them
(name, code, update). A preset names one of them by its ``NAME``.

Output feedback
---------------
``of_dfmrac`` and ``of_mrac`` are ``dfmrac`` and ``new_mrac`` (same features, law and
Table-12 gains) on the observer-based reference model of :mod:`npmdm_cli.control.observer`
(Lavretsky 2012; Lavretsky & Wise 2013, Ch. 14): ``x^`` replaces the differentiator of
Eq. (4) and ``x_m``, and ``s`` comes from the output error (the thesis's outlook, Ch. 6).

The features are :data:`npmdm_cli.control.features.FEATURES`. This module is the one list
of presets: the config schema, ``npmdm bench``, the README's preset list and the
twin-vs-kernel tests are built from or checked against :data:`PRESETS`.
"""

from __future__ import annotations

__all__ = ["PRESETS"]

BETA_S = ("x1", "x2", "one", "beta4", "beta5")  # Eq. (39)
X_TILDE = ("x1", "x2", "x_i")  # Eq. (135)
Y_TILDE = ("r", "r_dot", "r_ddot")  # Eq. (184)
TAYLOR = ("x1", "x2", "one", "x1_sq", "x2_sq", "x1_x2")  # Eq. (187)

# Table 12 gains.
GAMMA_OLD_1 = (10.0, 10.0, 2e4)
GAMMA_OLD_2 = (1.0, 100.0, 100.0)
GAMMA = (10.0, 10.0, 1e6, 1e2, 1e2)
GAMMA_U = (10.0, 10.0, 1e6, 1e2, 1e2, 10.0)
K2 = (10.0, 10.0, 1e3, 1e2, 1e2)
K3 = (10.0, 10.0, 10.0)
K4 = (10.0, 10.0, 10.0)
OMEGA1 = (0.8,) * 5
XI11 = (0.8,) * 3
XI21 = (0.8,) * 3

#: Presets: name -> (law, features, gains, omega or None). "Reduced" drops u_ad,1 and
#: u_ad,2 (Sections 5.1.1, 5.2.2). Table 12 gives no Taylor gains; we reuse the new
#: MRAC / DFMRAC gains for [x1, x2, 1] and the friction gains (1e2) for the three
#: quadratic terms (a documented choice, not the thesis's). The robust baselines use the
#: new MRAC's features and Gamma, and so does the dead-zone MRAC.
PRESETS: dict[str, tuple[str, tuple[str, ...], tuple[float, ...], tuple[float, ...] | None]] = {
    "pi_sfc": ("none", (), (), None),
    "old_mrac": ("integral", ("x1", "x2", "one"), GAMMA_OLD_1, None),
    "old_mrac_machine": ("integral", ("one", "x1", "x2"), GAMMA_OLD_2, None),
    "new_mrac": ("integral", BETA_S, GAMMA, None),
    "mrac_un": ("integral", (*BETA_S, "u_n"), GAMMA_U, None),
    "dfmrac": ("derivative_free", BETA_S, K2, OMEGA1),
    "dfmrac_un": (
        "derivative_free",
        (*BETA_S, *X_TILDE, *Y_TILDE),
        (*K2, *K3, *K4),
        (*OMEGA1, *XI11, *XI21),
    ),
    "new_mrac_reduced": ("integral", BETA_S[2:], GAMMA[2:], None),
    "dfmrac_reduced": ("derivative_free", BETA_S[2:], K2[2:], OMEGA1[2:]),
    "taylor_mrac": ("integral", TAYLOR, (*GAMMA[:3], 1e2, 1e2, 1e2), None),
    "taylor_dfmrac": ("derivative_free", TAYLOR, (*K2[:3], 1e2, 1e2, 1e2), (0.8,) * 6),
    "sigma_mrac": ("sigma", BETA_S, GAMMA, None),
    "e_mrac": ("e_mod", BETA_S, GAMMA, None),
    "proj_mrac": ("projection", BETA_S, GAMMA, None),
    "deadzone_mrac": ("dead_zone", BETA_S, GAMMA, None),
    # output feedback (Ch. 6 outlook, control.observer): the DFMRAC / new MRAC laws and
    # gains on the observer-based reference model (control.laws.options.OBSERVER_PRESETS)
    "of_dfmrac": ("derivative_free", BETA_S, K2, OMEGA1),
    "of_mrac": ("integral", BETA_S, GAMMA, None),
}
