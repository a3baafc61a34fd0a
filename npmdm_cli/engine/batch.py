"""Many runs in parallel numba threads: :func:`simulate_batch` (``prange`` over runs)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from npmdm_cli.engine.codes import N_TRACE
from npmdm_cli.engine.inputs import (
    RUN_DTYPE,
    Filter,
    Filters,
    Inputs,
    Law,
    Nominal,
    Observer,
    Outputs,
    Plant,
    ReferenceModel,
    Scenario,
    Signals,
    run_record,
)
from npmdm_cli.engine.loop import simulate


@njit(cache=True, error_model="numpy", parallel=True)
def simulate_batch(batch, e_out, w_out):
    """Run every run of ``batch`` (:class:`Inputs` with a leading run axis) in parallel.

    ``batch.run`` is an array of records; every array has the run axis first. Signals are
    padded to the longest run (run ``j`` uses ``run[j].n_steps`` samples) and the law's
    arrays to the largest feature count (``run[j].n_features``). No traces: the errors go
    to ``e_out[j, :n_steps]`` and the final weights to ``w_out[j, :n_features]``.
    Returns ``(status, samples_done)`` arrays.
    """
    # parfors take arrays, not tuples: unpack every field before the parallel loop
    runs = batch.run
    pp, x0, u_lim, pe = batch.plant
    r, rd, rdd, noise = batch.signals
    dv_a, dv_b, dv_c, dv_d = batch.filters.dv
    dob_a, dob_b, dob_c, dob_d = batch.filters.dob
    k_tilde, kf_tilde = batch.nominal
    am_d, bm_d, pb = batch.model
    features, gain, omega, w0 = batch.law
    obs_ad, obs_br, obs_by = batch.observer
    sc_vec, sc_idx, sc_k0, sc_nr, sc_v0, sc_v1, sc_hold = batch.scenario
    nrun = runs.shape[0]
    status = np.zeros(nrun, dtype=np.int64)
    done = np.zeros(nrun, dtype=np.int64)
    for j in prange(nrun):
        m = runs[j].n_steps
        nf = runs[j].n_features
        inp = Inputs(
            runs[j],
            Plant(pp[j], x0[j], u_lim[j], pe[j]),
            Signals(r[j, :m], rd[j, :m], rdd[j, :m], noise[j, :m]),
            Filters(
                Filter(dv_a[j], dv_b[j], dv_c[j], dv_d[j]),
                Filter(dob_a[j], dob_b[j], dob_c[j], dob_d[j]),
            ),
            Nominal(k_tilde[j], kf_tilde[j]),
            ReferenceModel(am_d[j], bm_d[j], pb[j]),
            Law(features[j, :nf], gain[j, :nf], omega[j, :nf], w0[j, :nf]),
            Observer(obs_ad[j], obs_br[j], obs_by[j]),
            Scenario(sc_vec[j], sc_idx[j], sc_k0[j], sc_nr[j], sc_v0[j], sc_v1[j], sc_hold[j, :m]),
        )
        empty_w = np.zeros((0, nf))
        out = Outputs(e_out[j, :m], np.zeros((0, N_TRACE)), empty_w, empty_w)
        st, kk, wf = simulate(inp, out, 0)
        status[j] = st
        done[j] = kk
        for i in range(nf):
            w_out[j, i] = wf[i]
    return status, done


def stack(inputs: list[Inputs]) -> tuple[Inputs, np.ndarray, np.ndarray]:
    """Stack runs into :func:`simulate_batch`'s ``(batch, e_out, w_out)``.

    Signals are zero-padded to the longest run, the law's arrays to the largest feature
    count; ``e_out`` (runs x samples) starts as NaN. All runs must share the filter shapes
    (the DOB kind).
    """
    runs = [
        run_record(i.run, n_steps=i.signals.r.shape[0], n_features=i.law.features.shape[0])
        for i in inputs
    ]  # the lengths from the arrays themselves
    n_max = max(int(r["n_steps"]) for r in runs)
    nf_max = max(int(r["n_features"]) for r in runs)

    def rows(get, dtype=np.float64) -> np.ndarray:
        return np.ascontiguousarray(np.stack([np.asarray(get(i), dtype) for i in inputs]))

    def padded(get, width: int, dtype=np.float64) -> np.ndarray:
        out = np.zeros((len(inputs), width), dtype)
        for j, i in enumerate(inputs):
            v = np.asarray(get(i), dtype)
            out[j, : v.shape[0]] = v
        return out

    def named(cls, get, pad: int | None = None, dtypes: dict[str, object] | None = None):
        return cls(
            *(
                padded(lambda i, f=f: getattr(get(i), f), pad, (dtypes or {}).get(f, np.float64))
                if pad is not None
                else rows(lambda i, f=f: getattr(get(i), f))
                for f in cls._fields
            )
        )

    batch = Inputs(
        run=np.array(runs, dtype=RUN_DTYPE),
        plant=named(Plant, lambda i: i.plant),
        signals=named(Signals, lambda i: i.signals, n_max),
        filters=Filters(
            dv=named(Filter, lambda i: i.filters.dv), dob=named(Filter, lambda i: i.filters.dob)
        ),
        nominal=named(Nominal, lambda i: i.nominal),
        model=named(ReferenceModel, lambda i: i.model),
        law=named(Law, lambda i: i.law, nf_max, {"features": np.int64}),
        observer=named(Observer, lambda i: i.observer),
        scenario=stack_scenarios([i.scenario for i in inputs], n_max),
    )
    return batch, np.full((len(inputs), n_max), np.nan), np.zeros((len(inputs), nf_max))


def stack_scenarios(scs: list[Scenario], n_max: int) -> Scenario:
    """Scenarios with a run axis: events padded with ones that never start.

    A padding event has ``k0`` past every run's end (so it never writes); the dropout masks
    are zero-padded to ``n_max`` if any run has one (a zero mask changes nothing).
    """
    ne = max(s.idx.shape[0] for s in scs)
    never = np.iinfo(np.int64).max // 2

    def col(field: str, fill, dtype) -> np.ndarray:
        out = np.full((len(scs), ne), fill, dtype)
        for j, s in enumerate(scs):
            v = getattr(s, field)
            out[j, : v.shape[0]] = v
        return out

    width = n_max if any(s.hold.shape[0] for s in scs) else 0
    hold = np.zeros((len(scs), width), np.uint8)
    for j, s in enumerate(scs):
        hold[j, : s.hold.shape[0]] = s.hold
    return Scenario(
        col("vec", 0, np.int64), col("idx", 0, np.int64), col("k0", never, np.int64),
        col("n_ramp", 0, np.int64), col("v0", 0.0, np.float64), col("v1", 0.0, np.float64),
        hold,
    )  # fmt: skip
