"""Tests for :mod:`npmdm_cli.models.parameters`: one module per thesis table, a registry."""

from __future__ import annotations

import pytest

from npmdm_cli.models import parameters
from npmdm_cli.models.parameters import (
    PARAMETER_SETS,
    TABLE1,
    TABLE10,
    parameter_set,
    table1,
    table10,
    table11,
)
from npmdm_cli.models.parameters.table11 import TABLE11_Q_LQR, TABLE11_R_LQR


def test_table1_values():
    # Table 1 ("Parameters of the system. Adapted from [19]")
    assert (TABLE1.mass_kg, TABLE1.stiffness_N_per_m, TABLE1.damping_N_s_per_m) == (
        1.875,
        299.0,
        10.34,
    )
    assert (TABLE1.motor_constant_N_per_A, TABLE1.resistance_coefficient) == (7.0, 1.0)
    assert TABLE1.friction.coulomb_N == TABLE1.friction.static_N == 0.0


def test_table10_values():
    # Table 10 ("Parameters of the system for the simulations")
    assert (TABLE10.mass_kg, TABLE10.stiffness_N_per_m, TABLE10.damping_N_s_per_m) == (
        1.7,
        350.0,
        15.0,
    )
    assert TABLE10.input_gain == pytest.approx(7.5 * 1.2 / 1.7, rel=1e-15)
    f = TABLE10.friction
    assert (f.coulomb_N, f.static_N, f.viscous_N_s_per_m) == (2.5, 5.0, 1.0)
    assert (f.stribeck_velocity_m_per_s, f.shape_factor) == (0.2, 0.2)


def test_table11_weights():
    # Table 11 / Eq. (18)-(19)
    assert TABLE11_Q_LQR == (1e8, 1e3, 4e13)
    assert TABLE11_R_LQR == 10.0


@pytest.mark.parametrize("module", [table1, table10, table11])
def test_each_module_cites_its_table(module):
    number = module.__name__.rsplit("table", 1)[-1]
    assert module.__doc__.startswith(f"Thesis Table {number}")


def test_registry_and_did_you_mean():
    assert parameter_set("table1") is TABLE1
    assert set(PARAMETER_SETS) == {"table1", "table10"}
    with pytest.raises(KeyError, match=r"did you mean 'table10'\?\); known: table1, table10"):
        parameter_set("tabel10")
    with pytest.raises(KeyError, match="unknown parameter set 'x'; known"):
        parameter_set("x")


def test_sets_are_immutable():
    with pytest.raises(Exception):  # noqa: B017, PT011 - pydantic's frozen-instance error
        TABLE10.mass_kg = 2.0  # type: ignore[misc]
    assert "PlantParameters" in parameters.__all__
