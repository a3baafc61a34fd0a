"""The machine extensions of issue 9 in the closed loop (config -> packing -> kernel).

Off by default: the packed inputs are today's. On: each option reaches the kernel where its
docstring says (feed-forward offset in K~_f but not in the reference model, DOB nominal in
P_n only, coloured noise in the noise signal, periodic error on the true position, the
second mass read by the sensor), and the closed loop shows its known effect: the velocity
offset's ``e = (dv / k_I) r_ddot`` (research notes §3), the periodic error's fixed point,
the rigid limit of the two-mass model. References are stated at each test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.optimize import brentq

from npmdm_cli.config.overrides import set_path
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.models import extended_plant as XP
from npmdm_cli.models.sensor import gauss_markov_noise
from npmdm_cli.study import simulation as S
from npmdm_cli.study.designs import make_design

NO_FRICTION = {"friction": {"coulomb_N": 0.0, "static_N": 0.0}}


def cfg(**kw) -> ExperimentConfig:
    base = dict(
        duration_s=0.05,
        sensor={"noise_std_m": 1e-9},
        dob={"kind": "classical"},
        controllers=["pi_sfc", "dfmrac"],
        reference={"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 1.0},
    )
    base.update(kw)
    return ExperimentConfig(**base)


def test_defaults_pack_todays_inputs():
    c = cfg()
    inp = S.prepare(c, c.controllers[0], 7)
    run, pe = inp.kernel.run, inp.kernel.plant.pe
    assert not run["plant_ext"] and run["periodic_amp"] == 0.0
    assert np.count_nonzero(pe) == 2 and pe[XP.E_ACT_GAIN] == 1.0
    assert np.array_equal(inp.kernel.nominal.kf_tilde, inp.design.K_f_tilde)
    white = np.random.default_rng(7).standard_normal(inp.n_steps) * 1e-9
    assert np.array_equal(inp.kernel.signals.noise, white)


def test_feedforward_offset_enters_kf_not_the_reference_model():
    base = cfg()
    c = cfg(controllers=[{"preset": "pi_sfc", "feedforward_offset": [1.0, 280.0, 0.5]}])
    a = S.prepare(base, base.controllers[0], 0).kernel
    b = S.prepare(c, c.controllers[0], 0).kernel
    np.testing.assert_array_equal(b.nominal.kf_tilde, a.nominal.kf_tilde + [1.0, 280.0, 0.5])
    assert np.array_equal(a.model.bm_d, b.model.bm_d) and np.array_equal(a.model.am_d, b.model.am_d)


def test_controller_defaults_by_preset_and_dotted_path():
    """``controller_defaults.pi_sfc.feedforward_offset.1=280`` (a sweep/overlay path)."""
    raw = {
        "duration_s": 0.05,
        "controllers": [
            "pi_sfc",
            "dfmrac",
            {"preset": "pi_sfc", "name": "own", "feedforward_offset": [0, 1, 0]},
        ],
        "reference": {"kind": "constant"},
    }
    set_path(raw, "controller_defaults.pi_sfc.feedforward_offset.1", 280.0)
    c = ExperimentConfig(**raw)
    kf = {x.label: S.prepare(c, x, 0).kernel.nominal.kf_tilde for x in c.controllers}
    design = make_design(c).K_f_tilde
    np.testing.assert_array_equal(kf["pi_sfc"], design + [0.0, 280.0, 0.0])
    np.testing.assert_array_equal(kf["dfmrac"], design)
    np.testing.assert_array_equal(kf["own"], design + [0.0, 1.0, 0.0])


def test_velocity_offset_gives_the_r_ddot_law():
    """Research notes §3: with dv on K~_f[1], the integrator supplies dv r_dot, so
    ``e = (dv / k_I) r_ddot``: RMSE = dv / k_I * A w^2 / sqrt(2). Frictionless Table-10 plant,
    no noise, DOB on, 1 mm at 1 Hz, window [1, 2] s: within 10 % (linear twin: 3908 nm)."""
    dv = 280.0
    c = cfg(
        duration_s=2.0,
        sensor={"noise_std_m": 0.0},
        plant=NO_FRICTION,
        controllers=[{"preset": "pi_sfc", "feedforward_offset": [0.0, dv, 0.0]}],
    )
    inp = S.prepare(c, c.controllers[0], 0)
    e = S.run(inp).e[10_000:]
    k_i = abs(inp.design.k_tilde[2])
    want = dv / k_i * 1e-3 * (2 * math.pi) ** 2 / math.sqrt(2)
    assert np.sqrt(np.mean(e**2)) == pytest.approx(want, rel=0.10)


def test_dob_nominal_mismatch_only_changes_the_dob():
    base = cfg()
    same = cfg(dob={"kind": "classical", "nominal": {"parameters": "table1"}})
    scaled = cfg(dob={"kind": "classical", "nominal": {"mass_scale": 2.0}})
    f0, f1, f2 = (S.prepare(x, x.controllers[0], 0).kernel.filters for x in (base, same, scaled))
    assert all(np.array_equal(a, b) for a, b in zip(f0.dob, f1.dob, strict=True))
    assert not np.array_equal(f0.dob.d, f2.dob.d)
    assert all(np.array_equal(a, b) for a, b in zip(f0.dv, f2.dv, strict=True))


def test_coloured_noise_uses_the_same_draws():
    c = cfg(sensor={"noise_std_m": 2e-9, "correlation_time_s": 1e-3})
    inp = S.prepare(c, c.controllers[0], 11)
    draws = np.random.default_rng(11).standard_normal(inp.n_steps)
    want = gauss_markov_noise(draws, 2e-9, c.sample_time_s, 1e-3)
    assert np.array_equal(inp.kernel.signals.noise, want)


def test_periodic_error_moves_the_true_position():
    """Reference 0, no noise: the loop zeroes the reading ``x + A sin(2 pi x / L + pi/2)``,
    so the stage rests at the root x* (brentq), and e_true = -x* (within 1 %)."""
    amp, lam = 2e-9, 316.5e-9
    c = cfg(
        duration_s=0.5,
        sensor={"periodic_error": {"amplitude_m": amp, "phase_rad": math.pi / 2}},
        plant=NO_FRICTION,
        controllers=["pi_sfc"],
        reference={"kind": "constant", "value_m": 0.0},
        metrics={"position": "true"},
    )
    e = S.run(S.prepare(c, c.controllers[0], 0)).e
    x_star = brentq(lambda x: x + amp * math.cos(2 * math.pi * x / lam), -2 * amp, 2 * amp)
    assert e[-1] == pytest.approx(-x_star, rel=0.01)
    assert abs(x_star) > 0.9 * amp


def test_stiff_second_mass_is_the_rigid_plant():
    """k12 = 1e9 N/m (a 8 kHz mode): the RMSE equals the one-mass loop's within 1 %."""
    one = cfg(duration_s=0.5)
    two = cfg(
        duration_s=0.5,
        plant={
            "two_mass": {"measured_mass_kg": 0.5, "stiffness_N_per_m": 1e9, "damping_N_s_per_m": 50}
        },
    )
    for a, b in zip(one.controllers, two.controllers, strict=True):
        ea = S.run(S.prepare(one, a, 3)).e[2000:]
        inp = S.prepare(two, b, 3)
        assert inp.substeps > 1  # the mode sets the substeps
        eb = S.run(inp).e[2000:]
        assert np.sqrt(np.mean(eb**2)) == pytest.approx(np.sqrt(np.mean(ea**2)), rel=0.01)


def test_batch_equals_serial_with_extensions():
    c = cfg(
        plant={"friction_model": "lugre", "actuator": {"time_constant_s": 1e-4}},
        sensor={
            "noise_std_m": 1e-9,
            "correlation_time_s": 1e-4,
            "periodic_error": {"amplitude_m": 1e-10},
        },
    )
    inputs = [S.prepare(c, x, 2) for x in c.controllers]
    for serial, batch in zip((S.run(i) for i in inputs), S.run_batch(inputs), strict=True):
        assert np.array_equal(serial.e, batch.e)


@pytest.mark.parametrize(
    ("extra", "key"),
    [
        ({"plant": {"friction_model": "lugre", **NO_FRICTION}}, "coulomb_N"),
        (
            {"plant": {"two_mass": {"measured_mass_kg": 2.0, "stiffness_N_per_m": 1e6}}},
            "measured_mass_kg",
        ),
        ({"plant": {"actuator": {"time_constant_s": 1e-6}, "substeps": 1}}, "substeps"),
        ({"plant": {"actuator": {"time_constant_s": 1e-9}}}, "machine extensions"),
        ({"controller_defaults": {"no_such": {"feedforward_offset": [0, 1, 0]}}}, "no_such"),
    ],
)
def test_bad_extension_configs_name_the_key(extra, key):
    with pytest.raises(ValidationError, match=key):
        cfg(**extra)


def test_gain_scale_and_initial_weights_by_preset_equal_the_controllers_own():
    """``controller_defaults.<preset>.gain_scale`` multiplies Table 12's gains and
    ``initial_weights`` starts the weights: the same run as the controller's own ``gains``
    and ``initial_weights``, and the preset's other controllers are untouched."""
    from npmdm_cli.control.presets import PRESETS

    gains = [2.5 * g for g in PRESETS["dfmrac"][2]]
    w0 = [0.0, 0.0, 1.0e-6, 0.0, 0.0]
    raw = {"duration_s": 0.2, "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 1}}
    by_default = ExperimentConfig(
        **raw,
        controllers=["dfmrac", "new_mrac"],
        controller_defaults={"dfmrac": {"gain_scale": 2.5, "initial_weights": w0}},
    )
    own = ExperimentConfig(
        **raw, controllers=[{"preset": "dfmrac", "gains": gains, "initial_weights": w0}]
    )
    plain = ExperimentConfig(**raw, controllers=["new_mrac"])
    a = S.run(S.prepare(by_default, by_default.controllers[0], 0))
    b = S.run(S.prepare(own, own.controllers[0], 0))
    np.testing.assert_array_equal(a.e, b.e)
    law = S.prepare(by_default, by_default.controllers[1], 0).kernel.law
    np.testing.assert_array_equal(
        law.gain, S.prepare(plain, plain.controllers[0], 0).kernel.law.gain
    )
    with pytest.raises(ValueError, match="initial_weights: 2 values"):
        ExperimentConfig(
            **raw,
            controllers=["dfmrac"],
            controller_defaults={"dfmrac": {"initial_weights": [0, 0]}},
        )


def test_k_atg_by_preset_reaches_the_features_only():
    raw = {"duration_s": 0.05, "reference": {"kind": "constant"}}
    c = ExperimentConfig(
        **raw, controllers=["dfmrac", "new_mrac"], controller_defaults={"dfmrac": {"k_atg": 77.0}}
    )
    rec = {x.label: S.prepare(c, x, 0).kernel.run for x in c.controllers}
    assert float(rec["dfmrac"]["k_atg"]) == 77.0
    assert float(rec["new_mrac"]["k_atg"]) == c.plant.k_atg


def test_feedforward_off_by_preset_is_eq12_for_that_preset_only():
    """``controller_defaults.pi_sfc.feedforward: false`` runs PI-SFC exactly as an experiment
    with ``feedforward: false`` (Eq. 12) and leaves the other presets on Eq. (31)."""
    raw = {"duration_s": 0.2, "reference": {"kind": "sine", "amplitude_m": 1e-5, "frequency_hz": 2}}
    by_default = ExperimentConfig(
        **raw,
        controllers=["pi_sfc", "dfmrac"],
        controller_defaults={"pi_sfc": {"feedforward": False}},
    )
    eq12 = ExperimentConfig(**raw, controllers=["pi_sfc"], feedforward=False)
    eq31 = ExperimentConfig(**raw, controllers=["pi_sfc", "dfmrac"])
    a = S.run(S.prepare(by_default, by_default.controllers[0], 0))
    b = S.run(S.prepare(eq12, eq12.controllers[0], 0))
    c = S.run(S.prepare(eq31, eq31.controllers[0], 0))
    np.testing.assert_allclose(a.e, b.e, rtol=0, atol=1e-15)
    assert np.max(np.abs(a.e - c.e)) > 1e-9  # the feed-forward matters on a 2 Hz sine
    np.testing.assert_array_equal(
        S.run(S.prepare(by_default, by_default.controllers[1], 0)).e,
        S.run(S.prepare(eq31, eq31.controllers[1], 0)).e,
    )


def test_integral_gain_scale_by_preset_scales_k_i_in_the_control_law_only():
    raw = {"duration_s": 0.05, "reference": {"kind": "constant"}}
    c = ExperimentConfig(
        **raw,
        controllers=["pi_sfc", "dfmrac"],
        controller_defaults={"pi_sfc": {"integral_gain_scale": 0.25}},
    )
    plain = ExperimentConfig(**raw, controllers=["pi_sfc", "dfmrac"])
    got = [S.prepare(c, x, 0).kernel for x in c.controllers]
    ref = [S.prepare(plain, x, 0).kernel for x in plain.controllers]
    np.testing.assert_array_equal(got[0].nominal.k_tilde[:2], ref[0].nominal.k_tilde[:2])
    assert got[0].nominal.k_tilde[2] == 0.25 * ref[0].nominal.k_tilde[2]
    np.testing.assert_array_equal(got[1].nominal.k_tilde, ref[1].nominal.k_tilde)
    np.testing.assert_array_equal(got[0].model.am_d, ref[0].model.am_d)
