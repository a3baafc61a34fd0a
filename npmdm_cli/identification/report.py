"""Writing an identification: parameter table, windows, overlay YAML, summary and figure.

Files written into the output directory by :func:`write_identification`:

``friction.csv``
    One row per parameter of Eq. (3) + offset: estimate, standard error, 95 % interval.
``segments.csv``
    The constant-velocity windows (:data:`~npmdm_cli.identification.segments.SEGMENT_COLUMNS`),
    used or rejected with the reason.
``overlay.yaml``
    Dotted config keys -> identified values (:func:`~npmdm_cli.identification.stribeck.overlay`);
    pass them as ``--set KEY=VALUE`` or copy them into a config.
``summary.json``
    Fit quality (residual RMS, R^2, R^2 of the folded curve), the stiffness subtracted,
    the estimator's settings and the source log.
``friction.png``
    The window forces against |v| (both directions, folded) with the fitted curve.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import yaml  # noqa: E402

from npmdm_cli.identification.segments import SteadyForces  # noqa: E402
from npmdm_cli.identification.stribeck import FrictionFit, overlay  # noqa: E402

__all__ = ["summary_lines", "write_identification"]


def _figure(fit: FrictionFit, forces: SteadyForces, path: Path) -> Path:
    f0 = fit.value("F_0")
    seg = forces.segments.dropna(subset=["velocity_m_s", "force_N"])
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    for used, marker, label in ((True, "o", "used"), (False, "x", "rejected")):
        part = seg[seg["used"] == used]
        for sgn, color in ((1, "C0"), (-1, "C1")):
            side = part[np.sign(part["velocity_m_s"]) == sgn]
            if len(side):
                ax.plot(np.abs(side["velocity_m_s"]), sgn * (side["force_N"] - f0), marker,
                        color=color, ls="none",
                        label=f"{label}, {'up' if sgn > 0 else 'down'}")  # fmt: skip
    speed = np.abs(fit.velocity)
    vv = np.geomspace(speed.min() / 2.0, speed.max() * 2.0, 300)
    ax.plot(vv, fit.predict(vv) - f0, "k-", lw=1.2, label="fitted Eq. (3)")
    ax.set_xscale("log")
    ax.set_xlabel("|v| (m/s)")
    ax.set_ylabel("sgn(v) (F - F_0) (N)")
    ax.set_title(
        f"Stribeck fit: residual RMS {fit.residual_rms_N:.3g} N, R\u00b2 (folded) {fit.r2_shape:.6f}"
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def summary_lines(fit: FrictionFit, forces: SteadyForces) -> list[str]:
    """Human-readable lines: one per parameter, then the fit quality."""
    lines = []
    for row in fit.table():
        lines.append(
            f"{row['parameter']:>5} = {row['estimate']:.6g} {row['unit']}  "
            f"(95 % CI {row['ci95_low']:.6g} .. {row['ci95_high']:.6g})"
        )
    seg = forces.segments
    lines.append(
        f"windows: {int(seg['used'].sum())} used of {len(seg)}; stiffness "
        f"{forces.stiffness_N_per_m:.6g} N/m ({'fitted' if forces.stiffness_fitted else 'given'})"
    )
    lines.append(
        f"static Stribeck fit: residual RMS {fit.residual_rms_N:.3g} N, R^2 {fit.r2:.6f}, "
        f"R^2 of the folded curve {fit.r2_shape:.6f}"
    )
    return lines


def write_identification(
    out_dir: Path,
    fit: FrictionFit,
    forces: SteadyForces,
    settings: dict,
    damping_subtracted: bool = True,
) -> list[Path]:
    """Write the files of the module docstring into ``out_dir``; returns their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    path = out_dir / "friction.csv"
    pd.DataFrame(fit.table()).to_csv(path, index=False, float_format="%.10g")
    written.append(path)
    path = out_dir / "segments.csv"
    forces.segments.to_csv(path, index=False, float_format="%.10g")
    written.append(path)
    path = out_dir / "overlay.yaml"
    header = (
        "# Identified by `npmdm identify friction` (Eq. 3); apply with --set KEY=VALUE.\n"
        "# plant.friction.*: the identified plant; design.friction.*: v_s and delta for the\n"
        "# friction features (Eq. 46-47) of new MRAC and DFMRAC.\n"
    )
    path.write_text(header + yaml.safe_dump(overlay(fit, damping_subtracted), sort_keys=False))
    written.append(path)
    path = out_dir / "summary.json"
    summary = {
        "residual_rms_N": fit.residual_rms_N,
        "r2": fit.r2,
        "r2_folded": fit.r2_shape,
        "n_windows_used": fit.n_points,
        "dof": fit.dof,
        "sign": fit.sign,
        "k_atg": fit.k_atg,
        "stiffness_N_per_m": forces.stiffness_N_per_m,
        "stiffness_fitted": forces.stiffness_fitted,
        "parameters": fit.table(),
        **settings,
    }
    path.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    written.append(path)
    written.append(_figure(fit, forces, out_dir / "friction.png"))
    return written
