"""The benchmark's baselines cross-check the kernel; ``npmdm bench`` keeps its fields.

* ``tests/reference/python_loop.py`` repeats the kernel's arithmetic in plain Python: on 200
  samples of the benchmark workload it must agree with ``kernel.simulate`` to 1e-9 relative
  in every traced signal, weight and regressor (it agrees bit for bit today).
* ``tests/reference/solve_ivp_loop.py`` is the continuous-time original of the same loop: its
  noise-free tracking error follows the sampled one.
* ``kernel.simulate_batch`` (numba threads) gives the serial kernel's results.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from npmdm_cli.bench import NO_SUITE, bench_config, find_benchmarks, load_module, truncate
from npmdm_cli.cli import app
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import dob as D
from npmdm_cli.control import features as F
from npmdm_cli.control.anti_windup import ANTI_WINDUP_KINDS
from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws import LAWS, MODULES
from npmdm_cli.control.observer import OBSERVER_KINDS
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.engine import codes as K
from npmdm_cli.engine.batch import simulate_batch
from npmdm_cli.models import extended_plant as XP
from npmdm_cli.models import plant as P
from npmdm_cli.models.friction import sign_code
from npmdm_cli.study.simulation import batch_args, prepare, run, run_statistics

ROOT = Path(__file__).resolve().parents[2]
BENCH_DIR = ROOT / "benchmarks"
REFERENCE = ROOT / "tests" / "reference"
# the module names benchmarks/speed.py gives them: one copy when both load them
PL = load_module(REFERENCE / "python_loop.py", "npmdm_reference_python_loop")
PC = load_module(REFERENCE / "python_parts.py", "npmdm_reference_python_parts")  # its codes
IV = load_module(REFERENCE / "solve_ivp_loop.py", "npmdm_reference_solve_ivp_loop")


def _kernel_table(out) -> np.ndarray:
    cols = [out.traces[name] for name in K.TRACE_COLUMNS]
    return np.column_stack([*cols, out.traces["W"], out.traces["phi"]])


def _same_statistics(twin, out, inputs) -> None:
    """The twin's saturation count and weight norm are the kernel's (bit for bit)."""
    stats = run_statistics(inputs.kernel.run, twin.samples_done, twin.n_sat, twin.w_sq_max)
    assert stats["w_norm_max"] == out.w_norm_max
    assert np.array_equal(stats["saturation_fraction"], out.saturation_fraction, equal_nan=True)


def test_python_loop_codes_match_the_kernel():
    for n in [n for n in dir(K) if n.startswith("STATUS_") and n != "STATUS_REASONS"]:
        assert getattr(PC, n) == getattr(K, n), n
    assert PC.N_TRACE == K.N_TRACE
    for n in [n for n in dir(F) if n.startswith("F_")]:
        assert getattr(PC, n) == getattr(F, n), n
    for name, code in LAWS.items():
        assert getattr(PC, f"LAW_{name.upper()}") == code, name
    for name, code in D.DOB_KINDS.items():
        assert getattr(PC, f"DOB_{name.upper()}") == code, name
    for n in [n for n in dir(P) if n.startswith("P_")]:
        assert getattr(PC, n) == getattr(P, n), n
    for n in [n for n in dir(XP) if n.startswith(("E_", "X_POS2", "N_EXT_PARAMS"))]:
        assert getattr(PC, n) == getattr(XP, n), n


def _twin_codes(prefix: str) -> dict[str, int]:
    """The twin's copy of a registry: ``{name: code}`` of its ``PREFIX_NAME`` constants."""
    return {n[len(prefix) :].lower(): getattr(PC, n) for n in dir(PC) if n.startswith(prefix)}


@pytest.mark.parametrize(
    "prefix,registry",
    [("LAW_", LAWS), ("DOB_", D.DOB_KINDS), ("OBSERVER_", None), ("AW_", ANTI_WINDUP_KINDS)],
    ids=["laws", "dob_kinds", "observer_kinds", "anti_windup_kinds"],
)
def test_the_twin_knows_every_registered_code_and_no_other(prefix, registry):
    """A law, DOB kind or observer mode registered in the package but not in the twin (or
    left in the twin after it left the registry) fails here; the agreement tests below
    run every registered one through both loops."""
    twin = _twin_codes(prefix)
    if registry is None:  # the observer modes are named by their feedback in configs
        assert sorted(twin.values()) == sorted(OBSERVER_KINDS.values())
        assert twin["none"] == OBSERVER_KINDS["none"]
    else:
        assert twin == registry
    assert sorted(_twin_codes("F_").values()) == sorted(FEATURES.values())


#: Workload of the registry-driven agreement tests: 200 samples, sensor noise, the
#: classical DOB, a 1 mm 1 Hz sine (every regressor entry moves).
REGISTRY_BASE = {
    "duration_s": 0.02,
    "sensor": {"noise_std_m": 1e-9},
    "dob": {"kind": "classical"},
    "reference": {"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 1.0},
}
#: Law parameters that put the law's own branch to work in that workload (the defaults
#: do elsewhere): the delayed weights of the derivative-free law, an active projection
#: bound and dead zone.
LAW_EXERCISE: dict[str, dict] = {
    "derivative_free": {"omega": [0.8] * 5, "delay_samples": 2},
    "projection": {"w_max": 1e-9},
    "dead_zone": {"e0": 1e-12},
}


def _agree(controller: dict | str, **extra) -> tuple:
    """Run ``controller`` in the kernel and the twin; assert bit-identical results."""
    cfg = ExperimentConfig(**{**REGISTRY_BASE, **extra, "controllers": [controller]})
    ctrl = cfg.controllers[0]
    inputs = prepare(cfg, ctrl, 5)
    out = run(inputs, trace_every=1)
    twin = PL.run(inputs, trace_every=1)
    status, done, w, e, trace = twin[:5]
    _same_statistics(twin, out, inputs)
    assert (status, done) == (out.status, out.samples_done) == (K.STATUS_OK, 200), ctrl.label
    assert np.array_equal(np.array(trace), _kernel_table(out)), ctrl.label
    assert np.array_equal(np.array(e), out.e), ctrl.label
    assert np.array_equal(np.array(w), out.w_final), ctrl.label
    return inputs, out


@pytest.mark.parametrize("module", MODULES, ids=[m.NAME for m in MODULES])
def test_python_loop_agrees_on_every_registered_law(module):
    """Every law of ``control.laws.MODULES``, at work (its weights move), bit for bit."""
    law = module.NAME
    inputs, out = _agree({"preset": "new_mrac", "law": law, **LAW_EXERCISE.get(law, {})})
    assert int(inputs.kernel.run["law"]) == LAWS[law]
    moved = np.abs(out.traces["W"][-1] - out.traces["W"][0]).max()
    assert (moved > 0.0) == (law != "none"), law


@pytest.mark.parametrize("feature", list(FEATURES))
def test_python_loop_agrees_on_every_registered_feature(feature):
    """Every regressor entry of ``control.features.FEATURES`` alone, integral law."""
    inputs, out = _agree({"preset": "new_mrac", "features": [feature], "gains": [1e2]})
    assert list(inputs.kernel.law.features) == [FEATURES[feature]]
    assert np.abs(out.traces["phi"]).max() > 0.0, feature


@pytest.mark.parametrize("preset", ["pi_sfc", "dfmrac"])
def test_python_loop_agrees_when_the_actuator_saturates(preset):
    """A 0.1 mm step from rest: u sits on its limit for a while, part of the window."""
    step = {"kind": "constant", "value_m": 1e-4}
    _, out = _agree(preset, reference=step, metrics={"window_s": (0.002, None)})
    assert 0.0 < out.saturation_fraction < 1.0
    assert (out.w_norm_max > 0.0) == (preset != "pi_sfc")


@pytest.mark.parametrize("kind", list(ANTI_WINDUP_KINDS))
@pytest.mark.parametrize("preset", ["pi_sfc", "dfmrac", "of_dfmrac"])
def test_python_loop_agrees_on_every_anti_windup_kind(kind, preset):
    """The step of the saturation test, where the integrator winds up, under each kind."""
    step = {"kind": "constant", "value_m": 1e-4}
    ctrl = {"preset": preset, "anti_windup": {"kind": kind, "gain": 0.7}}
    inputs, out = _agree(ctrl, reference=step, metrics={"window_s": (0.0, None)})
    assert int(inputs.kernel.run["anti_windup"]) == ANTI_WINDUP_KINDS[kind]
    assert out.saturation_fraction > 0.0


@pytest.mark.parametrize("kind", list(D.DOB_KINDS))
def test_python_loop_agrees_on_every_registered_dob_kind(kind):
    inputs, _ = _agree("dfmrac", dob={"kind": kind})
    assert int(inputs.kernel.run["dob"]) == D.DOB_KINDS[kind]


@pytest.mark.parametrize("kind", list(OBSERVER_KINDS))
def test_python_loop_agrees_on_every_registered_observer_mode(kind):
    """``none``: the differentiator; the others: the observer with that feedback."""
    ctrl = "dfmrac" if kind == "none" else {"preset": "dfmrac", "observer": {"feedback": kind}}
    inputs, _ = _agree(ctrl)
    assert int(inputs.kernel.run["observer"]) == OBSERVER_KINDS[kind]


@pytest.mark.parametrize("preset", list(PRESETS))
def test_python_loop_agrees_with_kernel(preset):
    """Every preset of the registry, 200 samples of the benchmark workload: every signal to
    1e-9 of its own scale (bit for bit today)."""
    cfg = bench_config(0.02)
    ctrl = next(c for c in cfg.controllers if c.label == preset)
    inputs = prepare(cfg, ctrl, 1)
    assert inputs.n_steps == 200
    out = run(inputs, trace_every=1)
    twin = PL.run(inputs, trace_every=1)
    status, done, w, e, trace = twin[:5]
    _same_statistics(twin, out, inputs)
    assert (status, done) == (out.status, out.samples_done) == (K.STATUS_OK, 200)
    ker = _kernel_table(out)
    py = np.array(trace)
    assert py.shape == ker.shape
    scale = np.maximum(np.abs(ker).max(axis=0), 1e-300)
    assert np.all(np.abs(py - ker) <= 1e-9 * scale)
    np.testing.assert_allclose(np.array(e), out.e, rtol=1e-9, atol=1e-9 * np.abs(out.e).max())
    np.testing.assert_allclose(np.array(w), out.w_final, rtol=1e-9, atol=1e-300)
    # the adaptive path was exercised (the dead zone's default e0 holds W at 0 here, by
    # design; its branch at work is test_python_loop_agrees_on_every_registered_law's)
    if PRESETS[preset][0] not in ("none", "dead_zone"):
        assert np.abs(out.traces["u_ad"]).max() > 0


def test_python_loop_agrees_on_robust_laws_and_options():
    """Projection, e-modification, filtered derivatives, quantisation: the other branches."""
    cfg = ExperimentConfig(
        duration_s=0.01,
        sensor={"noise_std_m": 1e-9, "quantisation_m": 1e-10},
        estimator={"derivatives": "filter"},
        dob={"kind": "classical"},
        controllers=["proj_mrac", "e_mrac", "taylor_dfmrac", "sigma_mrac", "deadzone_mrac"],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    for ctrl in cfg.controllers:
        inputs = prepare(cfg, ctrl, 3)
        out = run(inputs, trace_every=1)
        twin = PL.run(inputs, trace_every=1)
        trace = twin.trace
        _same_statistics(twin, out, inputs)
        ker = _kernel_table(out)
        scale = np.maximum(np.abs(ker).max(axis=0), 1e-300)
        assert np.all(np.abs(np.array(trace) - ker) <= 1e-9 * scale), ctrl.label


@pytest.mark.parametrize(
    "extra",
    [
        {"dob": {"kind": "snr"}},
        {"sensor": {"noise_std_m": 1e-9, "delay_samples": 2}, "plant": {"input_delay_samples": 1}},
        {"plant": {"initial_state": (2e-8, 0.0)}},
        {
            "dob": {"kind": "none"},
            "estimator": {"velocity": "true"},
            "metrics": {"position": "true"},
        },
    ],
    ids=["snr_dob", "delays", "x0_dob_at_rest", "no_dob_true_velocity"],
)
def test_python_loop_agrees_on_dob_delay_and_sensor_options(extra):
    base = {
        "duration_s": 0.01,
        "sensor": {"noise_std_m": 1e-9},
        "dob": {"kind": "classical"},
        "controllers": ["dfmrac", "new_mrac"],
        "reference": {"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    }
    cfg = ExperimentConfig(**{**base, **extra})
    for ctrl in cfg.controllers:
        inputs = prepare(cfg, ctrl, 5)
        out = run(inputs, trace_every=1)
        twin = PL.run(inputs, trace_every=1)
        status, done, _, _, trace = twin[:5]
        _same_statistics(twin, out, inputs)
        assert (status, done) == (out.status, out.samples_done)
        ker = _kernel_table(out)
        scale = np.maximum(np.abs(ker).max(axis=0), 1e-300)
        assert np.all(np.abs(np.array(trace) - ker) <= 1e-9 * scale), ctrl.label


MACHINE = {
    "sensor": {
        "noise_std_m": 1e-9,
        "correlation_time_s": 1e-3,
        "periodic_error": {"amplitude_m": 1e-9, "phase_rad": 0.4},
        "delay_samples": 1,
    },
    "dob": {"kind": "classical", "nominal": {"mass_scale": 1.1, "damping_scale": 2.0}},
    "plant": {
        "friction_model": "lugre",
        "lugre": {"sigma0_N_per_m": 3e6, "sigma1_N_s_per_m": 2e3},
        "actuator": {"time_constant_s": 1e-3, "gain_scale": 0.9},
        "position_force_N_per_m_k": [0.01, -100.0, 1e4],
        "two_mass": {"measured_mass_kg": 0.4, "stiffness_N_per_m": 1e7, "damping_N_s_per_m": 30},
        "input_delay_samples": 1,
    },
    "controllers": [{"preset": "pi_sfc", "feedforward_offset": [0, 280, 0]}, "dfmrac"],
    "controller_defaults": {"dfmrac": {"feedforward_offset": {"0": -42.7}}},
}


#: npmdm_fit4's LuGre and friction values with the exponential bristle update, which the
#: twin repeats step for step (extended_plant.strang_hold_ext)
LUGRE_EXPONENTIAL = {
    "friction_model": "lugre",
    "friction": {"coulomb_N": 0.0462227339632268, "static_N": 0.062116235578938014},
    "lugre": {
        "sigma0_N_per_m": 2941307.328413924,
        "sigma1_N_s_per_m": 393.0923651751264,
        "integrator": "exponential",
    },
}
SINE_2HZ = {"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 2.0}


@pytest.mark.parametrize(
    "extra",
    [
        MACHINE,
        {"plant": {"friction_model": "lugre"}, "metrics": {"position": "true"}},
        {
            "plant": {"two_mass": {"measured_mass_kg": 0.5, "stiffness_N_per_m": 4e6}},
            "estimator": {"velocity": "true"},
        },
        {"plant": {"actuator": {"time_constant_s": 5e-6}}},  # 15 RK4 substeps
        {"plant": LUGRE_EXPONENTIAL, "reference": SINE_2HZ},  # 1 substep
        {"plant": {**LUGRE_EXPONENTIAL, "substeps": 3}, "reference": SINE_2HZ},
    ],
    ids=[
        "all_extensions",
        "lugre_true_position",
        "two_mass_true_velocity",
        "stiff_lag",
        "lugre_exponential_one_substep",
        "lugre_exponential_three_substeps",
    ],
)
def test_python_loop_agrees_with_the_machine_extensions(extra):
    """Issue 9's extensions on: the twin stays bit-identical to the kernel (1 mm, 1 Hz)."""
    base = {
        "duration_s": 0.02,
        "sensor": {"noise_std_m": 1e-9},
        "dob": {"kind": "classical"},
        "controllers": ["pi_sfc", "dfmrac"],
        "reference": {"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 1.0},
    }
    cfg = ExperimentConfig(**{**base, **extra})
    assert cfg.plant.extended
    for ctrl in cfg.controllers:
        inputs = prepare(cfg, ctrl, 5)
        assert bool(inputs.kernel.run["plant_ext"])
        out = run(inputs, trace_every=1)
        twin = PL.run(inputs, trace_every=1)
        status, done, w, e, trace = twin[:5]
        _same_statistics(twin, out, inputs)
        assert (status, done) == (out.status, out.samples_done) == (K.STATUS_OK, 200)
        assert np.array_equal(np.array(trace), _kernel_table(out)), ctrl.label
        assert np.array_equal(np.array(e), out.e), ctrl.label
        assert np.array_equal(np.array(w), out.w_final), ctrl.label


# ---- issue 12: robustness scenarios (time-varying plant, sensor faults) ----
_SCENARIO = [
    {"kind": "plant", "parameter": "mass_kg", "at_s": 0.005, "factor": 1.2},
    {"kind": "plant", "parameter": "friction.coulomb_N", "at_s": 0.004, "ramp_s": 0.01, "factor": 1.5},
    {"kind": "plant", "parameter": "stiffness_N_per_m", "at_s": 0.002, "ramp_s": 0.015, "factor": 0.9},
    {"kind": "outliers", "at_s": 0.008, "duration_s": 0.001, "amplitude_m": 5e-8},
    {"kind": "dropout", "at_s": 0.012, "samples": 10},
]  # fmt: skip


@pytest.mark.parametrize("plant", [{}, {"friction_model": "lugre"}], ids=["stribeck", "lugre"])
def test_python_loop_agrees_with_a_scenario(plant):
    """Plant events, outliers and a dropout on: the twin stays bit-identical to the kernel."""
    cfg = ExperimentConfig(
        duration_s=0.02,
        sensor={"noise_std_m": 1e-9},
        plant=plant,
        controllers=["pi_sfc", "new_mrac", "dfmrac", "proj_mrac"],
        reference={"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 1.0},
        scenario={"events": _SCENARIO},
    )
    for ctrl in cfg.controllers:
        inputs = prepare(cfg, ctrl, 5)
        assert inputs.kernel.scenario.idx.shape[0] == 3 + bool(plant)  # + pe[E_M1] with LuGre
        out = run(inputs, trace_every=1)
        twin = PL.run(inputs, trace_every=1)
        status, done, w, e, trace = twin[:5]
        _same_statistics(twin, out, inputs)
        assert (status, done) == (out.status, out.samples_done) == (K.STATUS_OK, 200)
        assert np.array_equal(np.array(trace), _kernel_table(out)), ctrl.label
        assert np.array_equal(np.array(e), out.e), ctrl.label


def test_solve_ivp_loop_follows_a_payload_step():
    """Noise-free, friction off: the continuous loop with a mass step follows the kernel."""
    cfg = ExperimentConfig(
        duration_s=0.04,
        plant={"friction": {"coulomb_N": 0.0, "static_N": 0.0, "viscous_N_s_per_m": 0.0}},
        sensor={"noise_std_m": 0.0},
        dob={"kind": "none"},
        controllers=["pi_sfc"],
        reference={"kind": "sine", "amplitude_m": 1e-4, "frequency_hz": 5.0},
        scenario={
            "events": [{"kind": "plant", "parameter": "mass_kg", "at_s": 0.02, "factor": 2.0}]
        },
    )
    nominal = cfg.model_copy(update={"scenario": None})
    inputs = prepare(cfg, cfg.controllers[0], 1)
    e_k = run(inputs).e
    e_nom = run(prepare(nominal, cfg.controllers[0], 1)).e
    res = IV.simulate(cfg, inputs, 0.04, noise="none")
    assert res.success and res.samples == 400
    after = slice(200, 400)
    step_k, step_i = e_k[after] - e_nom[after], res.e[after] - e_nom[after]
    assert np.abs(step_k).max() > 0.05 * np.abs(e_nom).max()  # the step shows
    assert np.corrcoef(step_k, step_i)[0, 1] > 0.95
    assert abs(np.sqrt(np.mean(step_i**2)) / np.sqrt(np.mean(step_k**2)) - 1.0) < 0.2


def _sign_modes() -> list[str]:
    """The ``sign`` names the controller schema accepts (``Literal[...] | None``)."""
    from typing import get_args

    from npmdm_cli.control.laws.base import LawConfig

    literal = next(a for a in get_args(LawConfig.model_fields["sign"].annotation) if get_args(a))
    return list(get_args(literal))


@pytest.mark.parametrize("sign", _sign_modes())
def test_python_loop_agrees_on_every_sign_mode(sign):
    """The plant's and the friction features' sign (exact or atan, Section 1.4.2)."""
    inputs, _ = _agree({"preset": "new_mrac", "sign": sign}, plant={"sign": sign})
    assert (
        int(inputs.kernel.run["sign"]) == int(inputs.kernel.plant.pp[P.P_SIGN]) == sign_code(sign)
    )


def _ivp_inputs(law: str):
    cfg = ExperimentConfig(
        duration_s=0.002,
        sensor={"noise_std_m": 0.0},
        dob={"kind": "classical"},
        controllers=[{"preset": "new_mrac", "law": law, **LAW_EXERCISE.get(law, {})}],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    return cfg, prepare(cfg, cfg.controllers[0], 1)


@pytest.mark.parametrize("module", MODULES, ids=[m.NAME for m in MODULES])
def test_solve_ivp_loop_states_what_it_models_of_every_registered_law(module):
    """An ODE law's weights are states; the others run as PI-SFC and the model says so. A
    newly registered law fails here until the loop models it or names it PI-SFC only."""
    cfg, inputs = _ivp_inputs(module.NAME)
    _, x0, model = IV.build_rhs(cfg, inputs, noise="none")
    if module.CODE in IV.ODE_LAWS:
        assert f"{IV.ODE_LAWS[module.CODE]} law as ODE" in model and x0.size == 10 + 5
    else:
        assert model.startswith("PI-SFC+FF+DOB only") and x0.size == 7, model


def test_solve_ivp_loop_refuses_a_law_it_does_not_model(monkeypatch):
    """Not silently PI-SFC: an unknown code, or a registered law without its branch."""
    from npmdm_cli.engine.inputs import run_record

    cfg, inputs = _ivp_inputs("sigma")
    unknown = inputs.kernel._replace(run=run_record(inputs.kernel.run, law=len(LAWS)))
    with pytest.raises(ValueError, match=f"law {len(LAWS)} is not modelled"):
        IV.build_rhs(cfg, replace(inputs, kernel=unknown))
    monkeypatch.delitem(IV.ODE_LAWS, LAWS["sigma"])
    with pytest.raises(ValueError, match="law 'sigma' is not modelled"):
        IV.simulate(cfg, inputs, 0.002, noise="none")


def test_solve_ivp_loop_refuses_the_machine_extensions():
    cfg = ExperimentConfig(
        duration_s=0.002,
        plant={"friction_model": "lugre"},
        controllers=["pi_sfc"],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    with pytest.raises(ValueError, match="no machine extension"):
        IV.build_rhs(cfg, prepare(cfg, cfg.controllers[0], 1))


def test_solve_ivp_loop_refuses_anti_windup():
    cfg = ExperimentConfig(
        duration_s=0.002,
        controllers=[{"preset": "pi_sfc", "anti_windup": {"kind": "clamp"}}],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    with pytest.raises(ValueError, match="no anti-windup"):
        IV.build_rhs(cfg, prepare(cfg, cfg.controllers[0], 1))


def test_solve_ivp_loop_follows_the_sampled_loop():
    """Noise-free: the continuous loop's error tracks the kernel's (corr > 0.95, RMS +-20 %)."""
    cfg = ExperimentConfig(
        duration_s=0.02,
        sensor={"noise_std_m": 0.0},
        dob={"kind": "classical"},
        controllers=["pi_sfc"],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    inputs = prepare(cfg, cfg.controllers[0], 1)
    e_k = run(inputs).e
    res = IV.simulate(cfg, inputs, 0.02, noise="none")
    assert res.success and res.samples == 200
    rms_k, rms_i = np.sqrt(np.mean(e_k**2)), np.sqrt(np.mean(res.e**2))
    assert abs(rms_i / rms_k - 1.0) < 0.2
    assert np.corrcoef(e_k, res.e)[0, 1] > 0.95


def test_simulate_batch_matches_serial():
    cfg = bench_config(0.03)
    ctrls = {c.label: c for c in cfg.controllers}
    inputs = [
        prepare(cfg, ctrls["pi_sfc"], 1),
        truncate(prepare(cfg, ctrls["dfmrac_un"], 2), 170),
        prepare(cfg, ctrls["new_mrac"], 3),
    ]
    batch, e_out, w_out = batch_args(inputs)
    status, done, n_sat, w_sq = simulate_batch(batch, e_out, w_out)
    for j, inp in enumerate(inputs):
        out = run(inp)
        assert status[j] == out.status and done[j] == out.samples_done
        stats = run_statistics(inp.kernel.run, done[j], n_sat[j], w_sq[j])
        assert stats["w_norm_max"] == out.w_norm_max
        assert stats["saturation_fraction"] == out.saturation_fraction
        np.testing.assert_array_equal(e_out[j, : inp.n_steps], out.e)
        np.testing.assert_array_equal(w_out[j, : inp.n_features], out.w_final)
    assert np.isnan(e_out[1, 170:]).all()


def test_bench_full_json_fields():
    """``--full`` delegates to benchmarks/speed.py: the rows carry both ratios."""
    argv = ["bench", "--json", "--full", "--duration", "0.02", "--repeat", "1"]
    argv += ["--preset", "pi_sfc", "--preset", "dfmrac"]
    argv += [
        "--python-duration",
        "0.005",
        "--ivp-duration",
        "0.002",
        "--benchmarks",
        str(BENCH_DIR),
    ]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 0, res.output
    rows = json.loads(res.output)
    assert [r["controller"] for r in rows] == ["pi_sfc", "dfmrac"]
    for r in rows:
        for key in ("steps_per_s", "ns_per_step", "ratio_vs_python", "ivp_steps_per_s"):
            assert isinstance(r[key], float) and r[key] > 0, key
        assert r["adaptive_ns_per_step"] >= 0
        assert r["substeps_per_s"] == pytest.approx(r["steps_per_s"] * r["substeps"])
        assert r["ns_per_step"] == pytest.approx(1e9 / r["steps_per_s"])
        assert r["ratio_vs_python"] == pytest.approx(r["steps_per_s"] / r["python_steps_per_s"])
    assert "PI-SFC" in rows[1]["ivp_model"] and "not an ODE" in rows[1]["ivp_model"]
    # the loop runs the PI-SFC in the derivative-free law's place: no ratio against it
    assert rows[0]["ivp_compares"] and rows[0]["ratio_vs_solve_ivp"] > 0
    assert rows[1]["ivp_compares"] is False and rows[1]["ratio_vs_solve_ivp"] is None


def test_adaptive_cost_below_the_resolution_is_marked_not_negative():
    speed = load_module(BENCH_DIR / "speed.py", "npmdm_benchmarks_speed")
    rows = [
        {"controller": "pi_sfc", "ns_per_step": 1000.0},
        {"controller": "dfmrac", "ns_per_step": 900.0},  # noise: faster than the PI-SFC
        {"controller": "dfmrac_un", "ns_per_step": 1030.0},  # 30 ns < 5 % of 1000
        {"controller": "new_mrac", "ns_per_step": 1200.0},
    ]
    speed.set_adaptive(rows)
    assert [r["adaptive_ns_per_step"] for r in rows] == [0.0, 0.0, 30.0, 200.0]
    assert [speed._adaptive(r) for r in rows] == ["0", "<50", "<50", "200"]
    assert speed.ivp_compares(IV, "integral") and speed.ivp_compares(IV, "none")
    assert not speed.ivp_compares(IV, "derivative_free")


def _npmdm(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """``npmdm ARGS`` in a real interpreter, run from ``cwd``, no benchmarks/ hint in the env."""
    env = {k: v for k, v in os.environ.items() if k != "NPMDM_BENCHMARKS_DIR"}
    cmd = [sys.executable, "-c", "from npmdm_cli.cli import main; main()", *args]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


def test_thin_bench_runs_the_kernel_without_a_checkout(tmp_path, monkeypatch):
    """Kernel rows only; the missing suite is one line, and ``--full`` is a user's error."""
    import npmdm_cli.bench as B

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("NPMDM_BENCHMARKS_DIR", raising=False)
    monkeypatch.setattr(B, "__file__", str(tmp_path / "pkg" / "npmdm_cli" / "bench.py"))
    assert find_benchmarks() is None
    argv = ["bench", "--duration", "0.02", "--repeat", "2", "--preset", "dfmrac"]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 0, res.output
    lines = res.output.strip().splitlines()
    assert lines[0].split()[:3] == ["controller", "law", "features"]
    assert lines[1].split()[0] == "dfmrac" and len(lines) == 3
    assert lines[-1] == B.NO_SUITE
    quiet = CliRunner().invoke(app, [*argv, "-q"])
    assert quiet.exit_code == 0 and B.NO_SUITE not in quiet.output
    full = CliRunner().invoke(app, [*argv, "--full"])
    assert full.exit_code == 2 and B.NO_SUITE in full.output
    assert "Traceback" not in full.output


def test_thin_bench_json_in_a_subprocess(tmp_path):
    """The real command from a folder without benchmarks/: JSON rows of the kernel alone."""
    res = _npmdm(["bench", "--json", "--duration", "0.02", "--repeat", "2"], tmp_path)
    assert res.returncode == 0, res.stderr
    rows = json.loads(res.stdout)
    assert [r["controller"] for r in rows] == [c.label for c in bench_config().controllers]
    for r in rows:
        assert r["samples"] == 200 and r["ns_per_step"] == pytest.approx(1e9 / r["steps_per_s"])
        assert r["real_time_factor"] == pytest.approx(r["steps_per_s"] * 1e-4)
        assert "ratio_vs_python" not in r


def test_bench_full_from_an_installed_package_says_how_to_get_the_baselines(tmp_path):
    """The package alone (as pip installs it: no benchmarks/, no tests/), a real process:
    ``--full`` is one line naming what it needs and how to point at it, exit 2."""
    import shutil

    import npmdm_cli

    site = tmp_path / "site"
    src = Path(npmdm_cli.__file__).resolve().parent
    shutil.copytree(src, site / "npmdm_cli", ignore=shutil.ignore_patterns("__pycache__"))
    work = tmp_path / "work"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "NPMDM_BENCHMARKS_DIR"}
    env["PYTHONPATH"] = str(site)
    code = "import npmdm_cli, sys; from npmdm_cli.cli import main; print(npmdm_cli.__file__, file=sys.stderr); main()"
    argv = ["bench", "--full", "--duration", "0.02", "--repeat", "1", "--preset", "pi_sfc"]
    res = subprocess.run(
        [sys.executable, "-c", code, *argv],
        cwd=work, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    loaded, *message = res.stderr.strip().splitlines()
    assert Path(loaded).resolve().is_relative_to(site), loaded  # the copy, not the checkout
    assert res.returncode == 2 and res.stdout == ""
    assert len(message) == 1 and message[0].endswith(f"--full: {NO_SUITE}"), message
    assert "tests/reference/" in message[0] and "--benchmarks DIR" in message[0]


def test_bench_rejects_bad_benchmarks_folder(tmp_path):
    argv = ["bench", "--benchmarks", str(tmp_path), "--duration", "0.02", "--repeat", "1"]
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 2 and str(tmp_path) in res.output


def test_bench_rejects_unknown_preset():
    res = CliRunner().invoke(app, ["bench", "--preset", "nope", "--duration", "0.02"])
    assert res.exit_code == 2


# -- observer (control.observer): the twin follows the output-feedback mode bit for bit
@pytest.mark.parametrize("extra", [{}, {"dob": {"kind": "snr"}}], ids=["classical", "snr"])
def test_python_loop_agrees_with_the_observer(extra):
    base = {
        "duration_s": 0.02,
        "sensor": {"noise_std_m": 1e-9},
        "dob": {"kind": "classical"},
        "controllers": [
            "of_dfmrac",
            "of_mrac",
            {"preset": "of_dfmrac", "name": "of_dfmrac_est", "observer": {"feedback": "estimate"}},
            {"preset": "pi_sfc", "name": "pi_obs", "observer": {"v": 2.0}},
        ],
        "reference": {"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 1.0},
    }
    cfg = ExperimentConfig(**{**base, **extra})
    for ctrl in cfg.controllers:
        inputs = prepare(cfg, ctrl, 5)
        assert int(inputs.kernel.run["observer"]) == (1 if ctrl.label.endswith("_est") else 2)
        out = run(inputs, trace_every=1)
        twin = PL.run(inputs, trace_every=1)
        status, done, w, e, trace = twin[:5]
        _same_statistics(twin, out, inputs)
        assert (status, done) == (out.status, out.samples_done) == (K.STATUS_OK, 200)
        assert np.array_equal(np.array(trace), _kernel_table(out)), ctrl.label
        assert np.array_equal(np.array(e), out.e), ctrl.label
        assert np.array_equal(np.array(w), out.w_final), ctrl.label


def test_unknown_observer_code_is_a_bad_code_in_kernel_and_twin():
    from npmdm_cli.engine.inputs import run_record

    cfg = bench_config(0.002)
    ctrl = next(c for c in cfg.controllers if c.label == "of_dfmrac")
    inputs = prepare(cfg, ctrl, 1)
    bad = inputs.kernel._replace(run=run_record(inputs.kernel.run, observer=7))
    bad_inputs = replace(inputs, kernel=bad)
    assert run(bad_inputs).status == K.STATUS_BAD_CODE
    assert PL.run(bad_inputs)[0] == K.STATUS_BAD_CODE


@pytest.mark.parametrize("feedback", ["measured", "estimate"])
def test_solve_ivp_loop_follows_the_sampled_observer_loop(feedback):
    """Noise-free of_mrac: the continuous observer loop's error tracks the kernel's."""
    cfg = ExperimentConfig(
        duration_s=0.02,
        sensor={"noise_std_m": 0.0},
        dob={"kind": "classical"},
        controllers=[{"preset": "of_mrac", "observer": {"feedback": feedback}}],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 0.5},
    )
    inputs = prepare(cfg, cfg.controllers[0], 1)
    e_k = run(inputs).e
    res = IV.simulate(cfg, inputs, 0.02, noise="none")
    assert res.success and "observer" in res.model
    assert np.corrcoef(res.e, e_k)[0, 1] > 0.95
    assert 0.8 < np.sqrt(np.mean(res.e**2)) / np.sqrt(np.mean(e_k**2)) < 1.2


def test_kernel_variants_patch_every_numba_decorator_of_the_current_kernel(tmp_path):
    """Every variant of benchmarks/kernel_variants.py applies to the package as it is now."""
    import shutil

    sys.path.insert(0, str(BENCH_DIR))
    try:
        import kernel_variants as KV
    finally:
        sys.path.remove(str(BENCH_DIR))
    for name, patches in KV.VARIANTS.items():
        root = tmp_path / name
        shutil.copytree(
            KV._package_dir(), root / "npmdm_cli", ignore=shutil.ignore_patterns("__pycache__")
        )
        KV.apply(root, patches)
        if patches:  # every decorator of the loop carries the variant's setting (or none)
            loop = (root / "npmdm_cli" / "engine" / "loop.py").read_text()
            decorators = re.findall(r"njit\([^)]*\)", loop)
            assert decorators, name
            if name == "error_model_python":
                assert not any("error_model" in d for d in decorators), name
            else:
                setting = patches[0][1].split("(", 1)[1].split(",")[0]  # e.g. fastmath=True
                assert all(setting in d for d in decorators), (name, setting)
    with pytest.raises(ValueError, match="matches nothing"):
        KV.apply(tmp_path / "baseline", [("no such decorator", "")])


def test_a_preset_the_solve_ivp_loop_refuses_leaves_its_columns_empty():
    """The loop raises on what it does not model (a new law, say): the bench row says so
    in ``ivp_model`` and times nothing, instead of failing the whole bench."""
    from types import SimpleNamespace

    from npmdm_cli.study.simulation import prepare

    speed = load_module(BENCH_DIR / "speed.py", "npmdm_benchmarks_speed")
    cfg = bench_config(0.01)
    inputs = prepare(cfg, cfg.controllers[0], 1)

    def refuse(*_args, **_kw):
        raise ValueError("solve_ivp baseline: law 'new_law' is not modelled")

    pl = SimpleNamespace(run=lambda _inputs: None)
    iv = SimpleNamespace(pilot_atol=refuse, simulate=refuse)
    row = speed._baselines((pl, iv), cfg, inputs, 0.002, 0.002, 1)
    assert row["ivp_model"] == "not modelled: solve_ivp baseline: law 'new_law' is not modelled"
    assert "ivp_steps_per_s" not in row and row["python_steps_per_s"] > 0
