"""The pure-Python twin (``tests/reference/python_loop.py``) follows the kernel bit for bit.

It repeats the kernel's arithmetic in plain Python; every registered law, feature, DOB kind,
observer mode, anti-windup kind and sign mode, the machine extensions and the robustness
scenarios run through both on short workloads, and every traced signal, weight, regressor
and statistic must be equal. Its copy of the registries' codes is checked against them.
The ``solve_ivp`` loop is checked in ``test_solve_ivp_loop.py``, ``npmdm bench`` in
``test_bench_command.py``.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from npmdm_cli.bench import bench_config, load_module
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import dob as D
from npmdm_cli.control import features as F
from npmdm_cli.control.anti_windup import ANTI_WINDUP_KINDS
from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws import LAWS, MODULES
from npmdm_cli.control.observer import OBSERVER_KINDS
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.engine import codes as K
from npmdm_cli.models import extended_plant as XP
from npmdm_cli.models import plant as P
from npmdm_cli.models.friction import sign_code
from npmdm_cli.study.simulation import prepare, run, run_statistics

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "tests" / "reference"
# the module name benchmarks/speed.py gives it: one copy when both load it
PL = load_module(REFERENCE / "python_loop.py", "npmdm_reference_python_loop")
PC = load_module(REFERENCE / "python_parts.py", "npmdm_reference_python_parts")  # its codes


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


# robustness scenarios (time-varying plant, sensor faults)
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


# the observer (control.observer): the twin follows the output-feedback mode bit for bit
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
