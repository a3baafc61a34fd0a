"""The loop's start, computed before the compiled loop: the DOB's rest and the state's types."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.dob import dob_filter, rest_gains
from npmdm_cli.engine.start import initial_state
from npmdm_cli.models.parameters import TABLE1
from npmdm_cli.study import simulation as S


@pytest.mark.parametrize("kind", ["classical", "snr", "none"])
def test_rest_gains_solve_the_filter_at_rest(kind):
    """``G = (I - A)^-1 B``: a state ``z = G w`` is a fixed point of ``z+ = A z + B w``."""
    f = dob_filter(kind, TABLE1, 1000.0, 1e-4)
    g = rest_gains(f)
    assert g.shape == f.B.shape and g.flags.c_contiguous
    w = np.array([1e-3, 0.25])
    z = g @ w
    np.testing.assert_allclose(f.A @ z + f.B @ w, z, rtol=0, atol=1e-10 * np.abs(z).max())


def test_initial_state_has_the_types_the_loop_is_compiled_for():
    """C-ordered float64 arrays (int64 counts): another type would compile a second loop."""
    cfg = ExperimentConfig(
        duration_s=0.01,
        plant={"parameters": "table10", "initial_state": [1e-3, 0.0]},
        dob={"kind": "snr"},
        controllers=["dfmrac"],
        reference={"kind": "constant", "value_m": 1e-3},
    )
    st = initial_state(S.prepare(cfg, cfg.controllers[0], 0).kernel)
    for name, a in zip(st._fields, st, strict=True):
        want = np.int64 if name == "counts" else np.float64
        assert a.dtype == want and a.flags.c_contiguous, name
        assert numba.typeof(a).layout == "C", name
    assert st.zd.any()  # at rest on x0 = 1 mm, not zero
