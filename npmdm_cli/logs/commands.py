"""What ``npmdm metrics``, ``npmdm identify friction`` and ``npmdm export-trace`` do.

``metrics`` writes a measured log as a one-run results directory in the layout of
``npmdm run`` (``runs.csv``, ``manifest.json``, ``traces/log.npz``) and then calls
:func:`npmdm_cli.report.pages.report_experiment` on it, so a measured trace gets the same
metrics (:func:`npmdm_cli.analysis.metrics.error_metrics`), tables, plots and pages as a
simulated run. ``identify friction`` runs :mod:`npmdm_cli.identification` on a log.
Every user error is a :class:`~npmdm_cli.logs.reader.LogError` (one line, exit 2).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from npmdm_cli.analysis.metrics import METRIC_COLUMNS, error_metrics
from npmdm_cli.config.schema import DEFAULT_WINDOW_START_S
from npmdm_cli.logs.export import export_trace, trace_header
from npmdm_cli.logs.reader import LogError, parse_map, read_log
from npmdm_cli.models.parameters import PARAMETER_SETS

__all__ = ["export_trace_command", "identify_friction_command", "metrics_command"]

RUN_KEY = "log"


def default_window_start(t: np.ndarray) -> float:
    """Where ``npmdm run`` would start the metrics of a log this long.

    :data:`~npmdm_cli.config.schema.DEFAULT_WINDOW_START_S` after the log's first sample,
    or half the log if that is shorter: ``min(1 s, duration / 2)``, as a config that
    states no ``metrics.window_s`` (the start transient left out).
    """
    return float(t[0]) + min(DEFAULT_WINDOW_START_S, float(t[-1] - t[0]) / 2)


def _window(t: np.ndarray, start: float | None, end: float | None, path: Path) -> slice:
    t0 = default_window_start(t) if start is None else start
    t1 = t[-1] if end is None else end
    keep = np.flatnonzero((t >= t0) & (t <= t1))
    if keep.size < 2:
        raise LogError(f"{path}: window {t0:g}..{t1:g} s holds fewer than 2 samples")
    return slice(int(keep[0]), int(keep[-1]) + 1)


def window_line(t0: float, t1: float | None, defaulted: bool, recorded: bool = False) -> str:
    """The printed metric window; says where a default came from (``recorded``: the run's,
    from the exported trace's header)."""
    end = "the end" if t1 is None else f"{t1:g} s"
    why = " (default, as npmdm run: min(1 s, duration/2) to the end; --start/--end)"
    if recorded:
        why = " (the run's metrics.window_s, recorded in the trace; --start/--end)"
    return f"metric window: t from {t0:g} s to {end}" + (why if defaulted else "")


def log_title(path: Path, source) -> tuple[str, str | None]:
    """The experiment name a log's pages and figures show, and its controller if known.

    An exported trace names its run (``# npmdm source``): ``"table02_sine_sim, old_mrac
    (exported trace)"`` rather than the file's stem, which is the run key's hash.
    """
    if isinstance(source, dict) and source.get("experiment") and source.get("controller"):
        return f"{source['experiment']}, {source['controller']} (exported trace)", str(
            source["controller"]
        )
    return path.stem, None


def recorded_settings(path: Path) -> tuple[tuple[float, float | None] | None, int]:
    """The run's metric window and the decimation an exported trace's header records
    (``npmdm export-trace``); ``(None, 1)`` for a log without them."""
    header = trace_header(path)
    window = header.get("window_s")
    every = header.get("trace_every", 1)
    ok = isinstance(window, list) and len(window) == 2 and isinstance(window[0], int | float)
    ok = ok and (window[1] is None or isinstance(window[1], int | float))
    every = int(every) if isinstance(every, int) and every > 0 else 1
    return ((float(window[0]), None if window[1] is None else float(window[1])) if ok else None,
            every)  # fmt: skip


def decimation_warning(every: int) -> str | None:
    """One line when a trace keeps only every ``every``-th sample (None when it keeps all)."""
    if every <= 1:
        return None
    return (
        f"warning: the trace keeps every {every}th sample only: its max error and percentiles "
        "can be below the run's (npmdm run --set traces.every=1)"
    )


def metrics_command(
    log_path: Path,
    out_dir: Path | None = None,
    maps: list[str] | None = None,
    unit: str = "m",
    resample: bool = False,
    start: float | None = None,
    end: float | None = None,
    label: str | None = None,
) -> list[str]:
    """Metrics, tables and plots of a measured log; returns the lines to print.

    The error is ``e = r - y`` (Eq. 35-36 on the measured position, as the machine sees
    it), or, for a trace of ``npmdm export-trace``, the run's own ``e`` column (``r - x1``
    under ``metrics.position: "true"``); the window ``[start, end]`` is in the log's own time, by default that of
    ``npmdm run`` (:func:`default_window_start` to the end), and is printed and recorded.
    """
    optional = ("u", "u_ad", "u_dob", "e")
    log = read_log(log_path, ("r", "y"), optional, parse_map(maps), unit, resample)
    out_dir = Path(out_dir) if out_dir is not None else Path("results") / f"log_{log.path.stem}"
    title, controller = log_title(log.path, trace_header(log.path).get("source"))
    label = label or controller or "measured"
    recorded, every = recorded_settings(log.path)
    # an exported trace carries the run's own error (r - x1 under metrics.position "true")
    e = log.signals["e"] if recorded is not None and "e" in log.signals else None
    e = log.signals["r"] - log.signals["y"] if e is None else e
    from_trace = recorded is not None and start is None and end is None
    if from_trace:  # the run's window, not the default
        start, end = recorded
    win = _window(log.t, start, end, log.path)
    metrics = error_metrics(e[win], log.sample_time_s)
    (out_dir / "traces").mkdir(parents=True, exist_ok=True)
    arrays = {"t": log.t, "e": e, **log.signals}
    np.savez_compressed(out_dir / "traces" / f"{RUN_KEY}.npz", **arrays)
    row = {"run_key": RUN_KEY, "controller": label, "status": "ok", "reason": "", **metrics,
           "samples": int(win.stop - win.start), "sample_time_s": log.sample_time_s}  # fmt: skip
    pd.DataFrame([row]).to_csv(out_dir / "runs.csv", index=False)
    # the window as a config states it: the end open unless --end gives one
    window = [float(log.t[win.start]) if start is None else float(start),
              None if end is None else float(end)]  # fmt: skip
    manifest = {
        "experiment": title,
        "sweep_keys": [],
        "controllers": [label],
        "source_log": str(log.path),
        "unit": unit,
        "map": parse_map(maps),
        "resampled": log.resampled,
        "window_s": [float(log.t[win.start]), float(log.t[win.stop - 1])],
        "trace_every": every,
        "resolved_config": {"description": f"measured log {log.path}",
                            "metrics": {"position": "measured", "window_s": window}},
    }  # fmt: skip
    (out_dir / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    from npmdm_cli.report.pages import report_experiment

    written = report_experiment(out_dir)
    defaulted = from_trace or (start is None and end is None)
    lines = [window_line(window[0], window[1], defaulted, from_trace)]
    warning = decimation_warning(every)
    if warning:
        lines.append(warning)
    lines += [f"{key} = {metrics[key]:.6g}" for key in METRIC_COLUMNS]
    note = " (resampled onto a uniform grid)" if log.resampled else ""
    lines.append(f"{log.path}: {row['samples']} samples at {log.sample_time_s:.6g} s{note}")
    lines += [str(p) for p in (out_dir / "runs.csv", *written)]
    return lines


def identify_friction_command(
    log_path: Path,
    out_dir: Path | None = None,
    maps: list[str] | None = None,
    unit: str = "m",
    resample: bool = False,
    parameters: str = "table1",
    force_gain: float | None = None,
    stiffness: str = "fit",
    damping: float | None = None,
    sign: str = "exact",
    k_atg: float = 100.0,
    trim: float = 0.2,
) -> list[str]:
    """Fit the Stribeck friction of Eq. (3) to an identification log; returns lines to print.

    ``k_m k_r`` and ``d`` default to the parameter set ``parameters`` (Table 1: the design
    model, the machine's best known values; Table 10: the simulated plant); ``stiffness``
    is ``"fit"`` or a number [N/m].
    """
    from npmdm_cli.identification.report import summary_lines, write_identification
    from npmdm_cli.identification.segments import SegmentOptions, steady_forces
    from npmdm_cli.identification.stribeck import fit_stribeck

    if parameters not in PARAMETER_SETS:
        raise LogError(f"--parameters {parameters!r}: choose one of {', '.join(PARAMETER_SETS)}")
    if sign not in ("exact", "atan"):
        raise LogError(f"--sign {sign!r}: choose exact or atan")
    if not 0.0 <= trim < 0.5:
        raise LogError(f"--trim {trim:g}: must be >= 0 and < 0.5")
    try:
        c = None if stiffness == "fit" else float(stiffness)
    except ValueError:
        raise LogError(f"--stiffness {stiffness!r}: a number in N/m, or 'fit'") from None
    base = PARAMETER_SETS[parameters]
    gain = force_gain if force_gain is not None else (
        base.motor_constant_N_per_A * base.resistance_coefficient)  # fmt: skip
    d = damping if damping is not None else base.damping_N_s_per_m
    log = read_log(log_path, ("y", "u"), ("r",), parse_map(maps), unit, resample)
    try:
        forces = steady_forces(
            log.t, log.signals["y"], log.signals["u"], r=log.get("r"), force_gain_N=gain,
            stiffness_N_per_m=c, damping_N_s_per_m=d, options=SegmentOptions(trim=trim),
        )  # fmt: skip
        used = forces.used
        fit = fit_stribeck(used["velocity_m_s"].to_numpy(), used["force_N"].to_numpy(), sign,
                           k_atg)  # fmt: skip
    except ValueError as exc:
        raise LogError(f"{log.path}: {exc}") from None
    out_dir = (
        Path(out_dir) if out_dir is not None else Path("results") / f"identify_{log.path.stem}"
    )
    settings = {"source_log": str(log.path), "force_gain_N": gain, "damping_N_s_per_m": d,
                "parameters": parameters, "trim": trim, "resampled": log.resampled}  # fmt: skip
    written = write_identification(out_dir, fit, forces, settings)
    return [*summary_lines(fit, forces), *(str(p) for p in written)]


def export_trace_command(trace: Path, out: Path | None = None, unit: str = "m") -> list[str]:
    """Export a trace ``.npz`` as CSV (default: beside it, ``<key>.csv``)."""
    target = Path(out) if out is not None else Path(trace).with_suffix(".csv")
    return [str(export_trace(trace, target, unit))]
