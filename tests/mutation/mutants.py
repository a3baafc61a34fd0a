"""The mutants of the mutation check: one wrong equation each, and the tests that must catch it.

A mutant is ``(file relative to npmdm_cli/, exact source snippet, replacement)``. The snippet
must occur exactly once in the file; :mod:`tests.mutation.run` stops with the mutant's name
when it does not, so that a moved or reworded line is re-targeted rather than skipped.

``jit`` marks mutants of code that numba compiles into the loop (laws, features, friction,
plant, the loop itself): their copy gets an empty numba cache, so the kernel is compiled from
the mutated source (numba's cache watches only the file of the jitted function, not the
functions it inlines). The others reuse the warm cache of their worker.

``tests`` are pytest node ids relative to the tree, cheapest and most direct first; the run
stops at the first failure (the killing test). ``full`` mutants need minutes and run only
with ``--full``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    """One mutant: where, what, and which tests must kill it."""

    name: str
    what: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    jit: bool = False
    full: bool = False


ADAPTIVE = "tests/unit/control/test_adaptive.py"
LYAPUNOV = "tests/unit/control/test_adaptive_lyapunov.py"
FEATURES = "tests/unit/control/test_features.py"
ESTIMATORS = "tests/unit/models/test_estimators.py"
PLANT = "tests/unit/models/test_plant.py"
TWIN = "tests/benchmarks/test_bench.py::test_python_loop_agrees_with_kernel"

MUTANTS: tuple[Mutant, ...] = (
    # -- the loop: control output and feed-forward (Eq. 31)
    Mutant(
        "M6",
        "control output forced to 0 in the loop",
        "engine/loop.py",
        "u_c = (un - uad - udob) / (1.0 + d_u)",
        "u_c = 0.0 * (un - uad - udob) / (1.0 + d_u)",
        (f"{ADAPTIVE}::test_every_preset_runs[pi_sfc]",),
        jit=True,
    ),
    Mutant(
        "M4",
        "r_ddot feed-forward term of Eq. (31) dropped",
        "engine/loop.py",
        "un += kf_tilde[0] * rk + kf_tilde[1] * rdk + kf_tilde[2] * rddk",
        "un += kf_tilde[0] * rk + kf_tilde[1] * rdk",
        (f"{LYAPUNOV}::test_weights_converge_to_eq39", f"{TWIN}[new_mrac]"),
        jit=True,
    ),
    Mutant(
        "FF_RDOT",
        "r_dot feed-forward term of Eq. (31) dropped",
        "engine/loop.py",
        "un += kf_tilde[0] * rk + kf_tilde[1] * rdk + kf_tilde[2] * rddk",
        "un += kf_tilde[0] * rk + kf_tilde[2] * rddk",
        (f"{LYAPUNOV}::test_weights_converge_to_eq39", f"{TWIN}[new_mrac]"),
        jit=True,
        full=True,
    ),
    Mutant(
        "S_SIGN",
        "sign of the error s = e^T P B~ (Eq. 50) flipped",
        "engine/loop.py",
        "s = (y - xm[0]) * pb[0] + (v - xm[1]) * pb[1] + (xi - xm[2]) * pb[2]",
        "s = -((y - xm[0]) * pb[0] + (v - xm[1]) * pb[1] + (xi - xm[2]) * pb[2])",
        (f"{LYAPUNOV}::test_lyapunov_function_does_not_rise[stiffness_damping]",),
        jit=True,
    ),
    # -- the laws (control/laws/*)
    Mutant(
        "M1",
        "integral law (Eq. 62) sign flipped",
        "control/laws/integral.py",
        "w[i] += ts * gain[i] * phi[i] * s",
        "w[i] -= ts * gain[i] * phi[i] * s",
        (
            f"{ADAPTIVE}::test_mrac_weights_drift_dfmrac_weights_stay_bounded",
            f"{ADAPTIVE}::test_integral_law_is_forward_euler[new_mrac]",
        ),
        jit=True,
    ),
    Mutant(
        "M1_TABLE2",
        "integral law (Eq. 62) sign flipped, seen by the Table 2 weights test",
        "control/laws/integral.py",
        "w[i] += ts * gain[i] * phi[i] * s",
        "w[i] -= ts * gain[i] * phi[i] * s",
        (
            "tests/reproduction/test_reproduction.py::test_table02_weights_have_the_direction_of_eq62",
        ),
        jit=True,
    ),
    Mutant(
        "INT_GAIN",
        "integral law (Eq. 62) gain doubled",
        "control/laws/integral.py",
        "w[i] += ts * gain[i] * phi[i] * s",
        "w[i] += 2.0 * ts * gain[i] * phi[i] * s",
        (f"{ADAPTIVE}::test_integral_law_is_forward_euler[new_mrac]",),
        jit=True,
        full=True,
    ),
    Mutant(
        "DF_SIGN",
        "derivative-free law (Eq. 102) sign of K phi s flipped",
        "control/laws/derivative_free.py",
        "w[i] = omega[i] * hist[slot, i] + gain[i] * phi[i] * s",
        "w[i] = omega[i] * hist[slot, i] - gain[i] * phi[i] * s",
        (f"{ADAPTIVE}::test_dfmrac_omega_zero_is_k_phi_s",),
        jit=True,
    ),
    Mutant(
        "DF_DELAY",
        "derivative-free law (Eq. 102) uses W(t - Ts) instead of W(t - tau)",
        "control/laws/derivative_free.py",
        "w[i] = omega[i] * hist[slot, i] + gain[i] * phi[i] * s",
        "w[i] = omega[i] * w[i] + gain[i] * phi[i] * s",
        (f"{ADAPTIVE}::test_dfmrac_delayed_recursion",),
        jit=True,
    ),
    Mutant(
        "SIGMA_LEAK",
        "sigma-modification leakage with the wrong sign",
        "control/laws/sigma.py",
        "/ (1.0 + ts * gain[i] * sigma)",
        "/ (1.0 - ts * gain[i] * sigma)",
        (f"{ADAPTIVE}::test_leakage_laws_are_implicit_euler[sigma]",),
        jit=True,
    ),
    Mutant(
        "EMOD_LEAK",
        "e-modification leakage mu abs(s) dropped",
        "control/laws/e_mod.py",
        "leak = mu * abs(s)",
        "leak = 0.0 * mu * abs(s)",
        (f"{ADAPTIVE}::test_leakage_laws_are_implicit_euler[e_mod]",),
        jit=True,
        full=True,
    ),
    Mutant(
        "PROJ_SIGN",
        "projection law: the projected step subtracted",
        "control/laws/projection.py",
        "w[i] += ts * scratch[i]",
        "w[i] -= ts * scratch[i]",
        (f"{ADAPTIVE}::test_sigma_and_projection_bound_the_drift",),
        jit=True,
    ),
    Mutant(
        "DZ_SIGN",
        "dead-zone law: sign flipped outside the zone",
        "control/laws/dead_zone.py",
        "w[i] += ts * gain[i] * phi[i] * s",
        "w[i] -= ts * gain[i] * phi[i] * s",
        (
            "tests/unit/control/test_dead_zone.py::"
            "test_weights_freeze_inside_the_zone_and_follow_the_integral_law_outside",
        ),
        jit=True,
    ),
    # -- the features (control/features.py)
    Mutant(
        "F_BETA4",
        "beta4 (Eq. 46) loses its 1 - (Stribeck shape)",
        "control/features.py",
        "return (1.0 - stribeck_shape(v, vs, delta)) * sign_approx(v, sign_mode, katg)",
        "return stribeck_shape(v, vs, delta) * sign_approx(v, sign_mode, katg)",
        (f"{FEATURES}::test_feature_value_is_its_formula[beta4]",),
        jit=True,
    ),
    Mutant(
        "F_X2",
        "feature x2 reads the position instead of the velocity",
        "control/features.py",
        "if code == F_X2:\n        return v",
        "if code == F_X2:\n        return y",
        (f"{FEATURES}::test_feature_value_is_its_formula[x2]",),
        jit=True,
    ),
    Mutant(
        "F_X1X2",
        "Taylor feature x1 x2 (Eq. 187) becomes x1^2",
        "control/features.py",
        "return y * v",
        "return y * y",
        (f"{FEATURES}::test_feature_value_is_its_formula[x1_x2]",),
        jit=True,
        full=True,
    ),
    Mutant(
        "F_RDD",
        "feature r_ddot (Eq. 184) reads r_dot",
        "control/features.py",
        "if code == F_RDD:\n        return rdd",
        "if code == F_RDD:\n        return rd",
        (f"{FEATURES}::test_feature_value_is_its_formula[r_ddot]",),
        jit=True,
        full=True,
    ),
    # -- friction (models/friction.py, Eq. 3) and the plant (Eq. 1-2)
    Mutant(
        "FR_COULOMB",
        "friction (Eq. 3): the Coulomb level replaced by the static one",
        "models/friction.py",
        "return (coulomb + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) + viscous * v",
        "return (static + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) + viscous * v",
        (f"{PLANT}::test_stribeck_force_exact_sign_matches_eq3",),
        jit=True,
    ),
    Mutant(
        "FR_VISCOUS",
        "friction (Eq. 3): viscous term with the wrong sign",
        "models/friction.py",
        "return (coulomb + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) + viscous * v",
        "return (coulomb + (static - coulomb) * g) * sign_approx(v, sign_mode, k_atg) - viscous * v",
        (f"{PLANT}::test_stribeck_force_exact_sign_matches_eq3",),
        jit=True,
    ),
    Mutant(
        "PLANT_STIFF",
        "plant (Eq. 1): spring force with the wrong sign",
        "models/plant.py",
        "pp[P_KM] * pp[P_KR] * u - pp[P_STIFF] * x1",
        "pp[P_KM] * pp[P_KR] * u + pp[P_STIFF] * x1",
        (f"{PLANT}::test_open_loop_without_friction_matches_expm",),
        jit=True,
    ),
    # -- filters designed in Python: DOB, differentiator, reference model
    Mutant(
        "DOB_Q",
        "classical DOB filter Q (Eq. 33): 1/(tau s + 1)^2 loses its damping term",
        "models/estimators.py",
        "p1, p0 = 2.0 / tau, 1.0 / tau**2",
        "p1, p0 = 1.0 / tau, 1.0 / tau**2",
        (f"{ESTIMATORS}::test_dob_continuous_transfer_functions",),
    ),
    Mutant(
        "SNR_QN",
        "SNR-DOB noise filter Q_n = 2/(tau s + 2) with the wrong corner",
        "models/estimators.py",
        "wn = 2.0 / tau  # Q_n = wn / (s + wn)",
        "wn = 1.0 / tau  # Q_n = wn / (s + wn)",
        ("tests/unit/models/test_snr_dob.py::test_realisation_matches_formulas_exact",),
    ),
    Mutant(
        "DIFF_POLE",
        "differentiator G_a (Eq. 4): the 2/tau of (tau s + 1)^2 halved",
        "models/estimators.py",
        "a = np.array([[0.0, 1.0], [-1.0 / t2, -2.0 / tau]])",
        "a = np.array([[0.0, 1.0], [-1.0 / t2, -1.0 / tau]])",
        (f"{ESTIMATORS}::test_differentiator_continuous_realisation",),
    ),
    Mutant(
        "REF_MODEL",
        "reference model (Eq. 41/66): the integrator state integrates +x_m1",
        "study/packing.py",
        "am[2] = [-ts, 0.0, 1.0]",
        "am[2] = [ts, 0.0, 1.0]",
        (f"{LYAPUNOV}::test_package_reference_model_is_the_sampled_loop",),
    ),
    # -- sensor, metrics, claims
    Mutant(
        "M3",
        "Gauss-Markov correlation time x 1.1",
        "models/sensor.py",
        "return math.exp(-sample_time_s / correlation_time_s)",
        "return math.exp(-sample_time_s / (1.1 * correlation_time_s))",
        ("tests/unit/models/test_sensor.py",),
    ),
    Mutant(
        "WINDOW",
        "metrics window starts at 0 whatever window_s says",
        "study/packing.py",
        "i0 = min(n, int(np.ceil(t0 / ts - 1e-9)))",
        "i0 = 0",
        ("tests/unit/study/test_window.py",),
    ),
    Mutant(
        "M5",
        "claim reductions multiplied by 1.1",
        "published/claims.py",
        "return float(100.0 * red.to_numpy().mean())",
        "return float(110.0 * red.to_numpy().mean())",
        ("tests/unit/published/test_claim_figures.py",),
    ),
    Mutant(
        "CLAIM_UN",
        "unknown-input claim compares dfmrac_un with new MRAC",
        "published/claims.py",
        'UN_PAIRS = (("mrac_un", "new_mrac"), ("dfmrac_un", "dfmrac"))',
        'UN_PAIRS = (("mrac_un", "new_mrac"), ("dfmrac_un", "new_mrac"))',
        ("tests/unit/published/test_claim_figures.py",),
    ),
    Mutant(
        "CLAIM_ONE_SIDED",
        "a reduction claim judged one-sided again (at least published - 20 points)",
        "published/claims.py",
        "return bool(abs(simulated - published) <= tol + 1e-9)",
        "return bool(simulated >= published - tol)",
        ("tests/unit/published/test_claims_criterion.py",),
    ),
    # -- reproduce --check (it must not pass by accident)
    Mutant(
        "CHECK_NO_EXPECTATION",
        "a missing or empty expectation passes (the expected folder removed)",
        "thesis/check.py",
        'return [f"no expectation in {exp_path} (missing or empty; see --update-expected)"]',
        "return []",
        ("tests/unit/thesis/test_check.py",),
    ),
    Mutant(
        "CHECK_VERDICT_ONLY",
        "claims compared by their verdict only, not by their figures",
        "thesis/check.py",
        "        for col in CLAIM_FIGURES:\n            if not _same_figure(e[col], n[col]):",
        "        for col in CLAIM_FIGURES:\n            if False:",
        ("tests/unit/thesis/test_check.py",),
    ),
    Mutant(
        "CHECK_LEFT_MERGE",
        "cells of the run missing from the expectation are not checked (a left merge)",
        "thesis/check.py",
        'reproduced, on=on, how="outer", suffixes=("_exp", ""), indicator=True',
        'reproduced, on=on, how="left", suffixes=("_exp", ""), indicator=True',
        ("tests/unit/thesis/test_check.py",),
    ),
    Mutant(
        "CHECK_NAN_PASSES",
        "a NaN expected value passes anything",
        "thesis/check.py",
        "        if not math.isfinite(a):\n",
        "        if False:\n",
        ("tests/unit/thesis/test_check.py",),
    ),
    Mutant(
        "VERDICT_BAR",
        "a table is reproduced with 50 % of its cells within x1.5 (the bar loosened)",
        "published/verdicts.py",
        "BARS: tuple[Bar, ...] = (Bar(REPRODUCED, 1.5, 0.8), Bar(PARTLY, 2.0, 0.5))",
        "BARS: tuple[Bar, ...] = (Bar(REPRODUCED, 1.5, 0.5), Bar(PARTLY, 2.0, 0.5))",
        ("tests/unit/published/test_verdicts.py",),
    ),
    Mutant(
        "CONFORMAL_OWN_FOLD",
        "a fold's conformal band is calibrated on its own errors too (a leak)",
        "calibration/folds.py",
        'conformal_halfwidth(r[in_group & ~(p["fold"] == fold).to_numpy()], level)',
        "conformal_halfwidth(r[in_group], level)",
        ("tests/unit/calibration/test_conformal.py",),
    ),
    Mutant(
        "CONFORMAL_ORDER",
        "the conformal half-width is the ceil(n level)-th score (no finite-sample correction)",
        "published/bands.py",
        "k = int(np.ceil((a.size + 1) * level))",
        "k = int(np.ceil(a.size * level))",
        ("tests/unit/calibration/test_conformal.py",),
    ),
)

#: Mutants that are listed but not run (none: the removed expectation is CHECK_NO_EXPECTATION).
DEFERRED: tuple[tuple[str, str], ...] = ()
