"""The Stribeck estimator on synthetic windows: exact recovery, interval coverage, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from npmdm_cli.identification.stribeck import PARAMETERS, fit_stribeck, overlay, stribeck_model
from npmdm_cli.models.friction import SIGN_ATAN, SIGN_EXACT, stribeck_force_array
from npmdm_cli.models.parameters import TABLE10

FR = TABLE10.friction
#: Table 10 (Appendix A.1) in the order of PARAMETERS, with a 0.05 N offset.
TRUE = np.array([FR.coulomb_N, FR.static_N, FR.stribeck_velocity_m_per_s, FR.shape_factor,
                 FR.viscous_N_s_per_m, 0.05])  # fmt: skip
SPEEDS = np.geomspace(1.4e-4, 5e-3, 10)
V = np.concatenate([SPEEDS, -SPEEDS])


@pytest.mark.parametrize(("sign", "code"), [("exact", SIGN_EXACT), ("atan", SIGN_ATAN)])
def test_model_is_the_plants_eq3(sign, code) -> None:
    got = stribeck_model(TRUE, V, sign, 100.0) - TRUE[5]
    want = stribeck_force_array(V, FR.coulomb_N, FR.static_N, FR.viscous_N_s_per_m,
                                FR.stribeck_velocity_m_per_s, FR.shape_factor, code, 100.0)  # fmt: skip
    np.testing.assert_allclose(got, want, rtol=1e-12)


@pytest.mark.parametrize("sign", ["exact", "atan"])
def test_noise_free_windows_give_table10_back(sign) -> None:
    fit = fit_stribeck(V, stribeck_model(TRUE, V, sign, 100.0), sign=sign, k_atg=100.0)
    np.testing.assert_allclose(fit.estimate, TRUE, rtol=1e-4, atol=1e-7)
    assert fit.residual_rms_N < 1e-9
    assert fit.r2_shape > 1 - 1e-12


def test_intervals_cover_the_truth_about_95_percent_of_the_time() -> None:
    rng = np.random.default_rng(7)
    clean = stribeck_model(TRUE, V, "exact")
    n, hits = 30, np.zeros(len(PARAMETERS))
    for _ in range(n):  # 2e-6 N: the window-force noise of the 1 nm simulation (1.4e-6 N)
        fit = fit_stribeck(V, clean + rng.normal(0.0, 2e-6, V.size))
        hits += (fit.ci_low <= TRUE) & (TRUE <= fit.ci_high)
    # 95 % nominal; binomial sd for n = 30 is 4 %. At 100x this noise the linearised
    # intervals under-cover (v_s: 47 %): the model is far from linear there.
    assert np.all(hits / n >= 0.8), dict(zip([p[0] for p in PARAMETERS], hits / n, strict=True))


def test_r2_says_when_the_static_curve_does_not_fit() -> None:
    rng = np.random.default_rng(1)
    wiggle = 0.05 * np.sin(40 * np.log(np.abs(V)))  # structure no Stribeck curve has
    good = fit_stribeck(V, stribeck_model(TRUE, V) + rng.normal(0, 1e-4, V.size))
    bad = fit_stribeck(V, stribeck_model(TRUE, V) + np.sign(V) * wiggle)
    assert good.r2_shape > 0.9999 and bad.r2_shape < 0.99
    assert bad.residual_rms_N > 100 * good.residual_rms_N


def test_refuses_too_few_windows_or_one_direction() -> None:
    with pytest.raises(ValueError, match="at least 7"):
        fit_stribeck(V[:3], np.ones(3))
    with pytest.raises(ValueError, match="one direction"):
        fit_stribeck(SPEEDS, stribeck_model(TRUE, SPEEDS))


def test_overlay_keys_validate_as_config_overrides() -> None:
    from npmdm_cli.config.overrides import apply_override
    from npmdm_cli.config.schema import ExperimentConfig

    fit = fit_stribeck(V, stribeck_model(TRUE, V))
    keys = overlay(fit)
    assert keys["design.friction.stribeck_velocity_m_per_s"] == pytest.approx(0.2, rel=1e-4)
    raw = {"duration_s": 0.01, "controllers": ["dfmrac"],
           "reference": {"kind": "constant"}}  # fmt: skip
    for key, value in keys.items():
        apply_override(raw, key, repr(value))
    cfg = ExperimentConfig.model_validate(raw)
    assert cfg.design.resolved().friction.shape_factor == pytest.approx(0.2, rel=1e-4)
    assert cfg.plant.resolved().friction.coulomb_N == pytest.approx(2.5, rel=1e-4)
