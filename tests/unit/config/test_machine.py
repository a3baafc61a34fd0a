"""Tests of the machine-extension options, each next to its physics (models.lugre,
actuator, structure, sensor, control.dob), and of the plant's PlantExtensions mixin.

Each option: the default is off (``extended`` False, P_n unchanged, no offset), bad values
are rejected with the key named, and the dotted-path form of ``feedforward_offset`` that an
overlay or a sweep builds (``{"1": 280}``) is read as a full vector.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from pydantic import ValidationError

from npmdm_cli.config import sections as M
from npmdm_cli.control.dob import DobNominalConfig
from npmdm_cli.control.laws import options as O
from npmdm_cli.models.actuator import ActuatorConfig
from npmdm_cli.models.lugre import LugreConfig
from npmdm_cli.models.parameters import TABLE1, TABLE10
from npmdm_cli.models.sensor import PeriodicErrorConfig
from npmdm_cli.models.structure import TwoMassConfig


def test_defaults_are_off():
    ext = M.PlantExtensions()
    assert not ext.extended
    assert ext.extension_problem(TABLE10) is None
    assert M.SensorConfig().correlation_time_s == 0.0
    assert M.SensorConfig().periodic_error.amplitude_m == 0.0
    assert DobNominalConfig().resolve(TABLE1) is TABLE1
    assert O.resolved_feedforward_offset("pi_sfc", None, {}) is None


@pytest.mark.parametrize(
    "opt",
    [
        {"friction_model": "lugre"},
        {"actuator": {"time_constant_s": 1e-3}},
        {"actuator": {"gain_scale": 0.9}},
        {"position_force_N_per_m_k": [0.0, -3000.0]},
        {"two_mass": {"measured_mass_kg": 0.4, "stiffness_N_per_m": 1e6}},
    ],
)
def test_each_plant_option_switches_the_extended_plant_on(opt):
    assert M.PlantExtensions(**opt).extended


def test_zero_polynomial_is_off():
    assert not M.PlantExtensions(position_force_N_per_m_k=[0.0, 0.0]).extended


def test_lugre_sigma2_defaults_to_the_viscous_term():
    """sigma2 = Table 10's 1 N s/m, so that the steady state is Eq. (3)."""
    assert LugreConfig().values(TABLE10) == (2.0e6, 1.0e3, 1.0)
    assert LugreConfig(sigma2_N_s_per_m=3.0).values(TABLE10)[2] == 3.0


@pytest.mark.parametrize(
    ("model", "data", "key"),
    [
        (LugreConfig, {"sigma0_N_per_m": 0.0}, "sigma0_N_per_m"),
        (LugreConfig, {"sigma0_N_per_m": "2e6"}, "sigma0_N_per_m"),
        (LugreConfig, {"sigma3": 1.0}, "sigma3"),
        (ActuatorConfig, {"time_constant_s": -1e-3}, "time_constant_s"),
        (ActuatorConfig, {"gain_scale": 0.0}, "gain_scale"),
        (M.PlantExtensions, {"friction_model": "dahl"}, "friction_model"),
        (M.PlantExtensions, {"position_force_N_per_m_k": [0.0] * 7}, "position_force"),
        (TwoMassConfig, {"measured_mass_kg": 0.4}, "stiffness_N_per_m"),
        (PeriodicErrorConfig, {"period_m": 0.0}, "period_m"),
        (PeriodicErrorConfig, {"amplitude_m": 1e-3}, "amplitude_m"),
        (M.SensorConfig, {"correlation_time_s": -1.0}, "correlation_time_s"),
        (DobNominalConfig, {"mass_scale": 0.0}, "mass_scale"),
        (DobNominalConfig, {"parameters": "table2"}, "parameters"),
        (O.ControllerExtensions, {"feedforward_offset": [1.0, 2.0]}, "feedforward_offset"),
        (O.ControllerExtensions, {"feedforward_offset": {"3": 1.0}}, "feedforward_offset"),
        (O.ControllerExtensions, {"feedforward_offset": {"1": "280"}}, "feedforward_offset"),
        (O.ControllerExtensions, {"feedforward_offset": [0, True, 0]}, "feedforward_offset"),
    ],
)
def test_bad_values_name_their_key(model, data, key):
    with pytest.raises(ValidationError, match=key):
        model(**data)


def test_cross_checks_with_the_resolved_plant():
    no_friction = TABLE10.model_copy(update={"friction": TABLE1.friction})
    assert "coulomb_N" in M.PlantExtensions(friction_model="lugre").extension_problem(no_friction)
    heavy = M.PlantExtensions(two_mass={"measured_mass_kg": 1.7, "stiffness_N_per_m": 1e6})
    assert "measured_mass_kg" in heavy.extension_problem(TABLE10)


def test_dob_nominal_scales_and_parameter_set():
    n = DobNominalConfig(mass_scale=2.0, gain_scale=0.5).resolve(TABLE1)
    assert n.mass_kg == 2.0 * TABLE1.mass_kg
    assert n.motor_constant_N_per_A == 0.5 * TABLE1.motor_constant_N_per_A
    assert n.stiffness_N_per_m == TABLE1.stiffness_N_per_m
    assert DobNominalConfig(parameters="table10").resolve(TABLE1) is TABLE10


def test_feedforward_offset_from_a_dotted_path():
    """``controller_defaults.pi_sfc.feedforward_offset.1=280`` builds {"1": 280}."""
    d = O.ControllerDefaults(feedforward_offset={"1": 280})
    assert d.feedforward_offset == (0.0, 280.0, 0.0)
    assert O.ControllerDefaults(feedforward_offset={0: -42.7, "2": 1}).feedforward_offset == (
        -42.7,
        0.0,
        1.0,
    )
    assert O.ControllerExtensions(feedforward_offset=[1, 2, 3]).feedforward_offset == (1, 2, 3)


def test_own_offset_wins_over_the_preset_default():
    defaults = {"pi_sfc": O.ControllerDefaults(feedforward_offset=(0.0, 280.0, 0.0))}
    assert O.resolved_feedforward_offset("pi_sfc", None, defaults) == (0.0, 280.0, 0.0)
    assert O.resolved_feedforward_offset("pi_sfc", (1.0, 0, 0), defaults) == (1.0, 0, 0)
    assert O.resolved_feedforward_offset("dfmrac", None, defaults) is None


def test_position_force_limit_is_the_kernels():
    """The config takes a_0 ... a_MAX_DEGREE, the coefficients the kernel carries."""
    from npmdm_cli.models.position_force import MAX_DEGREE

    M.PlantExtensions(position_force_N_per_m_k=[1.0] * (MAX_DEGREE + 1))
    with pytest.raises(ValidationError, match="position_force"):
        M.PlantExtensions(position_force_N_per_m_k=[1.0] * (MAX_DEGREE + 2))


def test_config_module_is_numba_free():
    """The sections and the physics modules whose options they import (kernel functions)."""
    code = (
        "import sys, npmdm_cli.config.sections, npmdm_cli.models.lugre, npmdm_cli.models.actuator,"
        " npmdm_cli.models.structure, npmdm_cli.models.sensor, npmdm_cli.models.position_force,"
        " npmdm_cli.control.dob; print('numba' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_calibration_accepts_the_extension_paths():
    """Every option can be a free parameter of ``npmdm calibrate`` (a dotted config path)."""
    from npmdm_cli.calibration.config import check_path

    for path in (
        "controller_defaults.pi_sfc.feedforward_offset.1",
        "plant.lugre.sigma0_N_per_m",
        "plant.actuator.time_constant_s",
        "plant.position_force_N_per_m_k.1",
        "plant.two_mass.stiffness_N_per_m",
        "sensor.correlation_time_s",
        "sensor.periodic_error.amplitude_m",
        "dob.nominal.damping_scale",
    ):
        assert check_path(path) is None, path
    assert "unknown key" in check_path("plant.lugre.sigma9")
