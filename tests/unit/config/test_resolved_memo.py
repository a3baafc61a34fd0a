"""``ModelSpec.resolved`` is memoized exactly: the same spec, the same (immutable) result."""

from __future__ import annotations

from npmdm_cli.config import sections as S
from npmdm_cli.config.schema import ExperimentConfig

BASE = {
    "name": "t",
    "duration_s": 0.05,
    "controllers": ["pi_sfc"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
}


def config(**plant) -> ExperimentConfig:
    return ExperimentConfig.model_validate({**BASE, "plant": plant, "design": plant})


def test_the_key_reads_every_field_resolved_reads() -> None:
    base = config().plant.resolved()
    for name in set(S.ModelSpec.model_fields) - {"parameters", "friction"}:
        assert config(**{name: 0.5}).plant.resolved() != base, name


def test_an_equal_spec_shares_the_result_and_it_is_the_unmemoized_one() -> None:
    a, b = (
        config(mass_kg=1.5, friction={"coulomb_N": 0.3}),
        config(mass_kg=1.5, friction={"coulomb_N": 0.3}),
    )
    assert a.plant.resolved() is b.plant.resolved()
    assert a.plant.resolved() == a.plant._resolve()
    assert a.design.resolved() == a.design._resolve()


def test_every_difference_is_another_result() -> None:
    base = config(damping_N_s_per_m=0.0).plant.resolved()
    assert repr(config(damping_N_s_per_m=-0.0).plant.resolved().damping_N_s_per_m) == "-0.0"
    assert repr(base.damping_N_s_per_m) == "0.0"
    assert (
        config(parameters="table1").plant.resolved()
        != config(parameters="table10").plant.resolved()
    )
    fr = config(friction={"static_N": 0.5}).plant.resolved().friction
    assert fr.static_N == 0.5
