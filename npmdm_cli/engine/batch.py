"""Many runs in parallel threads: :func:`simulate_batch`, the serial kernel on each run.

The batch calls the same compiled :func:`~npmdm_cli.engine.loop.simulate` as a serial run,
with arguments of the same numba types, on ``numba.get_num_threads()`` Python threads:
the kernel releases the GIL (``nogil``), so the threads run in parallel, and no second
kernel is compiled. (A ``prange`` loop over runs compiled its own copy of the whole loop,
as long again as the serial kernel's compile, for no gain in speed.)
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np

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
    run_stats,
)
from npmdm_cli.engine.loop import simulate


def one_run(batch: Inputs, e_out: np.ndarray, j: int) -> tuple[Inputs, Outputs]:
    """Run ``j`` of ``batch`` as the serial kernel's :class:`Inputs` and :class:`Outputs`.

    Views of the batch's rows, cut to the run's samples and features: C-contiguous arrays
    of the serial run's dtypes, so the kernel's compiled code for serial runs is used.
    """
    run = batch.run[j]
    m = int(run["n_steps"])
    nf = int(run["n_features"])
    sig, law = batch.signals, batch.law
    sc = batch.scenario
    inp = Inputs(
        run,
        Plant(*(a[j] for a in batch.plant)),
        Signals(sig.r[j, :m], sig.rd[j, :m], sig.rdd[j, :m], sig.noise[j, :m]),
        Filters(
            Filter(*(a[j] for a in batch.filters.dv)),
            Filter(*(a[j] for a in batch.filters.dob)),
            batch.filters.dob_rest[j],
        ),
        Nominal(*(a[j] for a in batch.nominal)),
        ReferenceModel(*(a[j] for a in batch.model)),
        Law(law.features[j, :nf], law.gain[j, :nf], law.omega[j, :nf], law.w0[j, :nf]),
        Observer(*(a[j] for a in batch.observer)),
        Scenario(sc.vec[j], sc.idx[j], sc.k0[j], sc.n_ramp[j], sc.v0[j], sc.v1[j], sc.hold[j, :m]),
    )
    empty_w = np.zeros((0, nf))
    return inp, Outputs(e_out[j, :m], np.zeros((0, N_TRACE)), empty_w, empty_w, *run_stats())


def simulate_batch(
    batch: Inputs, e_out: np.ndarray, w_out: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Run every run of ``batch`` (:class:`Inputs` with a leading run axis) in parallel.

    ``batch.run`` is an array of records; every array has the run axis first. Signals are
    padded to the longest run (run ``j`` uses ``run[j].n_steps`` samples) and the law's
    arrays to the largest feature count (``run[j].n_features``). No traces: the errors go
    to ``e_out[j, :n_steps]`` and the final weights to ``w_out[j, :n_features]``.
    Returns ``(status, samples_done, n_sat, w_sq_max)`` arrays, the last two the runs'
    :class:`Outputs` statistics. The runs share ``numba.get_num_threads()`` threads; each
    is the serial kernel's run, bit for bit.
    """
    nrun = batch.run.shape[0]
    status = np.zeros(nrun, dtype=np.int64)
    done = np.zeros(nrun, dtype=np.int64)
    n_sat = np.zeros(nrun, dtype=np.int64)
    w_sq = np.zeros(nrun)

    def work(j: int) -> None:
        inp, out = one_run(batch, e_out, j)
        st, kk, wf = simulate(inp, out, 0)
        status[j] = st
        done[j] = kk
        n_sat[j] = out.n_sat[0]
        w_sq[j] = out.w_sq_max[0]
        nf = inp.law.features.shape[0]
        w_out[j, :nf] = wf[:nf]

    workers = max(1, min(nrun, numba.get_num_threads()))
    if workers == 1:
        for j in range(nrun):
            work(j)
    else:
        with ThreadPoolExecutor(workers, thread_name_prefix="npmdm-batch") as pool:
            for f in [pool.submit(work, j) for j in range(nrun)]:
                f.result()  # the first error, after every run has ended
    return status, done, n_sat, w_sq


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
        arrays = [np.asarray(get(i), dtype) for i in inputs]
        first = arrays[0]
        if first.ndim == 2 and first.flags.f_contiguous and not first.flags.c_contiguous:
            # keep each run's Fortran order, so that run j has the serial run's numba type
            out = np.empty((len(arrays), first.shape[1], first.shape[0]), dtype)
            out = out.transpose(0, 2, 1)
            for j, a in enumerate(arrays):
                out[j] = a
            return out
        return np.ascontiguousarray(np.stack(arrays))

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
            dv=named(Filter, lambda i: i.filters.dv),
            dob=named(Filter, lambda i: i.filters.dob),
            dob_rest=rows(lambda i: i.filters.dob_rest),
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
