"""The design check of ``npmdm validate``: the full design's verdict, without scipy where certain.

:func:`npmdm_cli.study.design_check.check_design` decides by numpy (``Q``/``R``,
controllability, the Hamiltonian's eigenvalues) when the stabilising LQR solution certainly
exists, and otherwise solves, so that every rejection is the solve's, word for word.
"""

from __future__ import annotations

import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.design import DesignError
from npmdm_cli.study import design_check as DC
from npmdm_cli.study.designs import make_design

BASE = {
    "name": "t",
    "duration_s": 0.05,
    "controllers": ["pi_sfc"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
}


def config(**design) -> ExperimentConfig:
    return ExperimentConfig.model_validate({**BASE, "design": design} if design else BASE)


def solves(monkeypatch: pytest.MonkeyPatch) -> list[ExperimentConfig]:
    """Count the calls of the full design (the solve) made by :func:`check_design`."""
    calls: list[ExperimentConfig] = []
    real = DC.make_design

    def counting(cfg):
        calls.append(cfg)
        return real(cfg)

    monkeypatch.setattr(DC, "make_design", counting)
    return calls


@pytest.mark.parametrize(
    "design",
    [{}, {"r_lqr": 2.0}, {"q_lqr": [1.0, 2.0, 3.0]}, {"mass_kg": 1.5}, {"parameters": "table10"}],
)
def test_a_certain_design_is_not_solved(design: dict, monkeypatch) -> None:
    calls = solves(monkeypatch)
    cfg = config(**design)
    DC.check_design(cfg)
    assert calls == []
    make_design(cfg)  # and the solve agrees


def _message(call, cfg) -> str:
    with pytest.raises(DesignError) as info:
        call(cfg)
    return str(info.value)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize(
    "design",
    [
        {"mass_kg": 1e-300},  # a degenerate design model (tests/integration robustness)
        {"q_lqr": [1e8, 1e3, 0.0]},  # x_I unobservable: the Hamiltonian's 0 on the axis
        {"q_lqr": [0.0, 0.0, 0.0]},
    ],
)
def test_a_failure_says_what_the_solve_says(design: dict) -> None:
    cfg = config(**design)
    assert _message(DC.check_design, cfg) == _message(make_design, cfg)


def test_a_design_on_the_axis_is_solved(monkeypatch) -> None:
    calls = solves(monkeypatch)
    with pytest.raises(DesignError, match="not Hurwitz"):
        DC.check_design(config(q_lqr=[1e8, 1e3, 0.0]))
    assert len(calls) == 1


def test_a_near_boundary_design_gets_the_solvers_verdict(monkeypatch) -> None:
    """A tiny integrator weight leaves a pole 1e-11 of the spectral radius from the axis:
    not certain, so it is solved, and the solve accepts it (as validate did before)."""
    calls = solves(monkeypatch)
    cfg = config(q_lqr=[1.75e8, 8.1e6, 0.105], r_lqr=1.1e-4)
    DC.check_design(cfg)
    assert len(calls) == 1
