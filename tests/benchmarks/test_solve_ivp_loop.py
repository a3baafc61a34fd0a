"""The ``solve_ivp`` loop (``tests/reference/solve_ivp_loop.py``) follows the sampled loop.

It is the continuous-time original of the kernel's loop: its noise-free tracking error
follows the sampled one (with a payload step, with the observer), it says what it models of
every registered law (a newly registered law fails here until the loop models it or names it
PI-SFC only), and it refuses what it does not model.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from npmdm_cli.bench import load_module
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.laws import LAWS, MODULES
from npmdm_cli.study.simulation import prepare, run

REFERENCE = Path(__file__).resolve().parents[2] / "tests" / "reference"
# the module name benchmarks/speed.py gives it: one copy when several load it
IV = load_module(REFERENCE / "solve_ivp_loop.py", "npmdm_reference_solve_ivp_loop")
#: Law parameters that put the law's own branch to work (as ``test_bench.py``'s twin tests).
LAW_EXERCISE: dict[str, dict] = {
    "derivative_free": {"omega": [0.8] * 5, "delay_samples": 2},
    "projection": {"w_max": 1e-9},
    "dead_zone": {"e0": 1e-12},
}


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
