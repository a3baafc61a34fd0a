"""Actuator and sensor latencies (not in the thesis; knobs for the sensitivity studies)."""

from __future__ import annotations

import numpy as np
import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.study import simulation as S


def cfg(**kw) -> ExperimentConfig:
    base = dict(
        duration_s=0.02,
        controllers=["pi_sfc"],
        reference={"kind": "constant", "value_m": 1e-6},
    )
    base.update(kw)
    return ExperimentConfig(**base)


@pytest.mark.parametrize("d", [1, 3])
def test_sensor_delay_reads_the_position_d_samples_ago(d):
    c = cfg(sensor={"delay_samples": d})
    tr = S.run(S.prepare(c, c.controllers[0], 0), trace_every=1).traces
    np.testing.assert_array_equal(tr["y"][d:], tr["x1"][:-d])
    np.testing.assert_array_equal(tr["y"][:d], 0.0)  # the stage rested at x0 = 0


@pytest.mark.parametrize("d", [1, 4])
def test_input_delay_holds_the_actuator_for_d_samples(d):
    """The controller acts from sample 0 (u != 0) but the stage moves only after d samples."""
    c = cfg(plant={"input_delay_samples": d, "friction": {"coulomb_N": 0, "static_N": 0}})
    tr = S.run(S.prepare(c, c.controllers[0], 0), trace_every=1).traces
    assert tr["u"][0] != 0.0
    np.testing.assert_array_equal(tr["x1"][: d + 1], 0.0)
    assert tr["x1"][d + 1] != 0.0
    c0 = cfg(plant={"friction": {"coulomb_N": 0, "static_N": 0}})
    tr0 = S.run(S.prepare(c0, c0.controllers[0], 0), trace_every=1).traces
    assert tr0["x1"][1] != 0.0
