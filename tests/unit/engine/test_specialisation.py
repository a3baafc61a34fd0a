"""The loop's specialisations: the extended plant, and the full loop (robust laws, scenario
events and dropout), each compiled only for the runs that use it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control.laws import LAWS, MODULES
from npmdm_cli.engine import codes as K
from npmdm_cli.engine import inputs as I
from npmdm_cli.engine import plan
from npmdm_cli.engine.codes import STATUS_OK
from npmdm_cli.engine.loop import _specialisation, compiled_loop
from npmdm_cli.engine.plan import ROBUST_CODES
from npmdm_cli.engine.start import initial_state
from npmdm_cli.study import simulation as S


def _prepared(law: str, preset: str = "new_mrac", **extra: object) -> S.KernelInputs:
    cfg = ExperimentConfig(
        duration_s=0.01,
        sensor={"noise_std_m": 1e-9},
        controllers=[{"preset": preset, "law": law}],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 5 / (2 * math.pi)},
        **extra,
    )
    return S.prepare(cfg, cfg.controllers[0], 0)


@pytest.mark.parametrize("module", MODULES, ids=[m.NAME for m in MODULES])
def test_a_law_marked_robust_is_compiled_only_into_the_full_loop(module):
    """A law module's ``ROBUST`` says which loop holds its branch: without ``full_ws`` a
    robust law's run ends at once in bad code, any other law's run goes to the end; and
    :data:`ROBUST_CODES` holds the codes of the marked laws."""
    assert isinstance(module.ROBUST, bool)
    assert (module.CODE in ROBUST_CODES) == module.ROBUST
    p = _prepared(module.NAME)
    st = initial_state(p.kernel)
    out = I.outputs(p.n_steps, p.n_features, 0)
    status, done = compiled_loop(p.kernel, out, 0, st, None, None)
    if module.ROBUST:
        assert status == K.STATUS_BAD_CODE and done == 0
    else:
        assert status == STATUS_OK and done == p.n_steps


@pytest.fixture
def unplanned(monkeypatch):
    """No robust law expected (another test's matrix may have expected one)."""
    monkeypatch.setattr(plan, "_EXPECTED", [False])


@pytest.mark.parametrize("law", sorted(LAWS))
def test_only_a_robust_law_gets_the_robust_workspace(law, unplanned):
    p = _prepared(law)
    st = initial_state(p.kernel)
    ext_pe, full_ws = _specialisation(p.kernel, st)
    assert ext_pe is None
    assert (full_ws is st.scratch) == (LAWS[law] in ROBUST_CODES)
    assert (full_ws is None) == (LAWS[law] not in ROBUST_CODES)


def test_a_robust_law_in_the_thesis_laws_loop_ends_in_bad_code():
    """Without ``full_ws`` the loop has no branch for sigma: it ends the run at once."""
    p = _prepared("sigma")
    st = initial_state(p.kernel)
    out = I.outputs(p.n_steps, p.n_features, 0)
    status, done = compiled_loop(p.kernel, out, 0, st, None, None)
    assert status == K.STATUS_BAD_CODE and done == 0
    st = initial_state(p.kernel)
    status, done = compiled_loop(p.kernel, out, 0, st, None, st.scratch)
    assert status == K.STATUS_OK and done == p.n_steps


def test_a_matrix_with_a_robust_law_gives_every_run_the_robust_loop(unplanned):
    """After :func:`plan.expect` with a robust law every run takes that loop (one compile);
    with thesis laws only, nothing changes."""
    p = _prepared("integral")
    st = initial_state(p.kernel)
    plan.expect([LAWS["integral"], LAWS["derivative_free"]])
    assert _specialisation(p.kernel, st)[1] is None
    plan.expect([LAWS["integral"], LAWS["projection"]])
    assert _specialisation(p.kernel, st)[1] is st.scratch
    plan.expect([LAWS["integral"]])  # kept for the rest of the process
    assert _specialisation(p.kernel, st)[1] is st.scratch


def test_the_thesis_laws_give_the_same_result_in_either_loop():
    """The full loop's branches are not taken by the other runs: the same samples, bit for bit."""
    for law in ("integral", "derivative_free", "none"):
        p = _prepared(law)
        out = [I.outputs(p.n_steps, p.n_features, 1) for _ in range(2)]
        states = [initial_state(p.kernel) for _ in range(2)]
        done = [
            compiled_loop(p.kernel, out[0], 1, states[0], None, None),
            compiled_loop(p.kernel, out[1], 1, states[1], None, states[1].scratch),
        ]
        assert done[0] == done[1] == (STATUS_OK, p.n_steps), (law, done)  # ran, not refused
        np.testing.assert_array_equal(out[0].e, out[1].e)
        np.testing.assert_array_equal(out[0].trace, out[1].trace)
        np.testing.assert_array_equal(states[0].w, states[1].w)


def test_the_loop_is_compiled_without_reference_counting():
    """``_nrt=False``: no incref/decref per array copy in the loop's code (its compile)."""
    assert compiled_loop.targetoptions["_nrt"] is False
    inp = _prepared("integral").kernel
    st = initial_state(inp)
    out = I.outputs(inp.signals.r.shape[0], inp.law.features.shape[0], 0)
    status, done = compiled_loop(inp, out, 0, st, *_specialisation(inp, st))
    assert status == STATUS_OK and done == inp.signals.r.shape[0]
    assert np.isfinite(out.e).all()


#: runs that need the full loop without a robust law: scenario events, a dropout
_FULL_RUNS = {
    "events": [{"kind": "plant", "parameter": "mass_kg", "at_s": 0.005, "factor": 1.5}],
    "dropout": [{"kind": "dropout", "at_s": 0.004, "samples": 5}],
}


@pytest.mark.parametrize("kind", sorted(_FULL_RUNS))
def test_events_and_dropout_take_the_full_loop(kind, unplanned):
    """Given None, such a run ends at once in ``STATUS_BAD_CODE``; its own loop runs it."""
    p = _prepared("integral", scenario={"events": _FULL_RUNS[kind]})
    st = initial_state(p.kernel)
    assert _specialisation(p.kernel, st) == (None, st.scratch)
    out = I.outputs(p.n_steps, p.n_features, 0)
    status, done = compiled_loop(p.kernel, out, 0, st, None, None)
    assert status == K.STATUS_BAD_CODE and done == 0
    st = initial_state(p.kernel)
    status, done = compiled_loop(p.kernel, out, 0, st, *_specialisation(p.kernel, st))
    assert status == K.STATUS_OK and done == p.n_steps


def test_an_observer_run_takes_the_thesis_loop(unplanned):
    """The observer is in both loops: a matrix of observer and differentiator runs compiles one."""
    p = _prepared("integral", "of_mrac")
    st = initial_state(p.kernel)
    assert _specialisation(p.kernel, st) == (None, None)
    out = I.outputs(p.n_steps, p.n_features, 0)
    assert compiled_loop(p.kernel, out, 0, st, None, None) == (K.STATUS_OK, p.n_steps)


def test_the_full_loop_is_for_a_robust_law_or_events(unplanned):
    assert not plan.full_loop(LAWS["integral"], False)
    assert plan.full_loop(LAWS["integral"], True)
    assert plan.full_loop(LAWS["sigma"], False)
