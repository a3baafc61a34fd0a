"""The design check of ``npmdm validate``: a design known to succeed is not solved again.

:mod:`npmdm_cli.study.design_check` records a success as an empty file named by the exact
inputs, the source and the libraries; a failure is never recorded and always recomputed.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import pytest

from npmdm_cli import fingerprint
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.design import DesignError
from npmdm_cli.study import design_check as DC

BASE = {
    "name": "t",
    "duration_s": 0.05,
    "controllers": ["pi_sfc"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
}


def config(**design) -> ExperimentConfig:
    return ExperimentConfig.model_validate({**BASE, "design": design} if design else BASE)


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Every test gets an empty cache folder, and a fresh view of the environment."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    DC._environment.cache_clear()
    yield tmp_path / "cache" / "npmdm" / "designs"
    DC._environment.cache_clear()


def solves(monkeypatch: pytest.MonkeyPatch) -> list[ExperimentConfig]:
    """Count the calls of the full design (the solve) made by :func:`check_design`."""
    calls: list[ExperimentConfig] = []
    real = DC.make_design

    def counting(cfg):
        calls.append(cfg)
        return real(cfg)

    monkeypatch.setattr(DC, "make_design", counting)
    return calls


def test_a_success_is_recorded_and_not_solved_again(cache: Path, monkeypatch) -> None:
    calls = solves(monkeypatch)
    cfg = config()
    DC.check_design(cfg)
    assert len(calls) == 1
    assert [p.name for p in cache.iterdir()] == [DC.record_path(cfg).name]
    assert DC.record_path(cfg).stat().st_size == 0
    DC.check_design(cfg)
    DC.check_design(config())  # an equal config from scratch: the same record
    assert len(calls) == 1


def test_a_failure_is_never_recorded_and_says_the_same_each_time(cache, monkeypatch) -> None:
    calls = solves(monkeypatch)
    bad = config(mass_kg=1e-300)  # a degenerate design model (tests/integration robustness)
    messages = []
    for _ in range(2):
        with pytest.raises(DesignError) as info:
            DC.check_design(bad)
        messages.append(str(info.value))
    assert len(calls) == 2 and messages[0] == messages[1]
    assert not cache.exists() or not any(cache.iterdir())


@pytest.mark.parametrize(
    "design",
    [{"r_lqr": 2.0}, {"q_lqr": [1.0, 2.0, 3.0]}, {"mass_kg": 1.5}, {"lyapunov_q": [1, 2, 3]}],
)
def test_the_record_names_every_input(design: dict) -> None:
    assert DC.record_path(config(**design)) != DC.record_path(config())


def test_a_bit_of_difference_is_another_record() -> None:
    mass = config().design.resolved().mass_kg
    nudged = config(mass_kg=math.nextafter(mass, math.inf))  # one unit in the last place
    assert nudged.design.resolved().mass_kg != mass
    assert DC.record_path(nudged) != DC.record_path(config())


@pytest.mark.parametrize("what", ["source", "numpy", "machine"])
def test_the_record_names_the_source_the_libraries_and_the_machine(what, monkeypatch) -> None:
    before = DC.record_path(config())
    DC._environment.cache_clear()
    if what == "source":  # an edit of control/ or models/ (the design and what it calls)
        monkeypatch.setattr(DC, "source_hash", lambda *parts: "edited")
    elif what == "numpy":
        monkeypatch.setattr("numpy.__version__", "0.0.0")
    else:
        monkeypatch.setattr("platform.node", lambda: "another-host")
    assert DC.record_path(config()) != before


def test_the_source_hashed_covers_the_design_and_what_it_calls() -> None:
    parts = set(DC.DESIGN_SOURCES)
    assert {"control", "models", "study/designs.py", "study/design_check.py"} <= parts
    assert fingerprint.source_hash(*DC.DESIGN_SOURCES) == fingerprint.source_hash(
        "control", "models", "study/designs.py", "study/design_check.py"
    )


def test_an_unwritable_cache_only_costs_the_solve(tmp_path: Path, monkeypatch) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # mkdir under a file fails
    calls = solves(monkeypatch)
    DC.check_design(config())
    DC.check_design(config())
    assert len(calls) == 2


def test_without_a_home_the_design_is_solved(monkeypatch) -> None:
    monkeypatch.setattr(DC, "cache_root", lambda: None)
    calls = solves(monkeypatch)
    DC.check_design(config())
    assert len(calls) == 1 and DC.record_path(config()) is None


def test_cache_root_follows_xdg_and_home(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert fingerprint.cache_root() == tmp_path / "npmdm"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert fingerprint.cache_root() == tmp_path / "home" / ".cache" / "npmdm"


def test_a_design_that_warns_is_not_recorded_and_warns_each_time(cache, monkeypatch) -> None:
    real = DC.make_design

    def warning(cfg):
        warnings.warn("perturbed solve", RuntimeWarning, stacklevel=1)
        return real(cfg)

    monkeypatch.setattr(DC, "make_design", warning)
    for _ in range(2):
        with pytest.warns(RuntimeWarning, match="perturbed solve"):
            DC.check_design(config())
    assert not cache.exists() or not any(cache.iterdir())
