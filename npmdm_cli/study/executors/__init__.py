"""Executors: serial, numba-thread batch, process pool and Dask; one record per finished run.

Every executor hands each run's row to a :class:`~.base.Sink` the moment that run finishes;
the sink writes the record atomically (``runs/<key>.json``) before anything else happens.
What a kill (even ``kill -9``) can cost:

* serial: the one run in flight;
* numba threads: the chunk in flight, at most ``jobs`` runs (runs are batched by
  estimated cost, shortest first, ``jobs`` at a time); runs that keep traces: the runs in
  flight on the Python threads, at most ``jobs``;
* process pool and Dask: the runs in flight, at most ``jobs``.

Ctrl-C (SIGINT) and SIGTERM only set a flag (:func:`~.base.deferred_signals`): the compiled
kernel cannot be interrupted, and an exception raised while a numba parallel region returns
crashes the interpreter (exit 139). The serial and thread executors let the run or chunk in
flight finish and record it (the traced threads cancel the runs not started); the process
pool terminates its workers and Dask cancels its tasks at once. Then
:class:`~.base.Interrupted` is raised. Pool workers ignore SIGINT (the parent decides) and
die with their parent (``PR_SET_PDEATHSIG``).

The executors live in one module each: :mod:`.base` (the shared flag, worker count and
sink), :mod:`.local` (serial, numba threads, Python threads for traced runs), :mod:`.pool`
(process pool) and :mod:`.dask_cluster` (Dask); :func:`npmdm_cli.study.runner.run_records`
chooses from them. Callers import each from its module.
"""
