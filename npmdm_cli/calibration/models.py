"""``npmdm reproduce --model NAME``: the catalogue on a calibrated model, beside the nominal.

The model's overlay (``configs/machine/NAME.yaml``) is applied to every catalogue config as
``--set`` overrides. Its runs go to ``results/models/NAME/<experiment>/`` (own
``reproduction.csv``, ``claims.csv``); ``results/models/comparison.csv`` holds every
published cell with one row per model (``model`` = ``nominal`` or ``NAME``) and
``results/models/claims.csv`` each claim per model.

Note: the overlay changes the sensor settings of a config, and the noise seed derives from
them (``study.matrix``), so the model's runs see another noise realisation than the
calibration's (which pins the nominal seeds): same statistics, slightly different cells.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from npmdm_cli.calibration.output import overlay_sets, resolve_overlay


def _gather(root: Path, names: list[str]) -> pd.DataFrame:
    frames = []
    for name in names:
        path = root / name / "comparison.csv"
        if path.exists() and path.stat().st_size:
            f = pd.read_csv(path, dtype={"row": str})
            if len(f):
                f.insert(0, "experiment", name)
                frames.append(f)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def side_by_side(results_root: Path, model_root: Path, model: str) -> tuple[Path, Path]:
    """``models/comparison.csv`` and ``models/claims.csv`` with a ``model`` column."""
    out = model_root.parent
    comps, claims = [], []
    for label, root in (("nominal", Path(results_root)), (model, model_root)):
        for frames, name in ((comps, "reproduction.csv"), (claims, "claims.csv")):
            path = root / name
            if path.exists() and path.stat().st_size:
                f = pd.read_csv(path, dtype={"row": str})
                f.insert(0, "model", label)
                frames.append(f)
    comp_path, claims_path = out / "comparison.csv", out / "claims.csv"
    if comps:
        pd.concat(comps, ignore_index=True).to_csv(comp_path, index=False, float_format="%.6g")
    if claims:
        pd.concat(claims, ignore_index=True).to_csv(claims_path, index=False)
    return comp_path, claims_path


def reproduce_model(
    model: str,
    paths: list[Path],
    configs_dir: Path,
    results_root: Path,
    *,
    jobs: int = 1,
    echo: Callable[[str], None] = print,
) -> int:
    """Run ``paths`` with the model's overlay; returns the number of failed runs."""
    from npmdm_cli.report.pages import report_experiment
    from npmdm_cli.study.experiment import build_runs, run_experiment
    from npmdm_cli.thesis.claims import write_claims

    overlay = resolve_overlay(model, configs_dir)
    sets = overlay_sets(overlay)
    root = Path(results_root) / "models" / overlay.stem
    names, failed = [], 0
    for path in paths:
        raw, base, runs, name = build_runs(path, sets)
        _, manifest = run_experiment(path, runs, raw, base, name, root / name, jobs=jobs, sets=sets)
        report_experiment(root / name)
        failed += manifest["n_failed"]
        names.append(name)
        echo(f"{overlay.stem}/{name}: {len(runs)} runs ({manifest['n_failed']} failed)")
    _gather(root, names).to_csv(root / "reproduction.csv", index=False, float_format="%.6g")
    write_claims(root)
    comp, claims = side_by_side(Path(results_root), root, overlay.stem)
    echo(f"-> {comp}, {claims} (nominal and {overlay.stem} side by side)")
    return failed
