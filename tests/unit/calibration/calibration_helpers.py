"""A cheap synthetic calibration: Table 3's set-up shortened to 0.3 s, its cells replaced by
the simulation's own values at a known noise level (the target to recover)."""

from __future__ import annotations

import textwrap
from pathlib import Path

TRUE_SIGMA = 6.0e-10

#: The tiny experiment (``tests/data/tiny_noise.yaml``, shared with tests/unit/thesis).
EXPERIMENT = (Path(__file__).resolve().parents[2] / "data" / "tiny_noise.yaml").read_text()


def calibration_yaml(**over: str) -> str:
    """A thesis_simulation calibration of sensor.noise_std_m on the tiny experiment."""
    parts = {
        "name": "tiny",
        "protocol": "thesis_simulation",
        "parameters": "\n  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log, initial: 1.5e-9}",
        "experiments": "\n  - {config: tiny_noise.yaml, tables: [3], controllers: [old_mrac, new_mrac, dfmrac]}",
        "optimiser": "{method: least_squares, starts: 1, max_evaluations: 25, fd_step: 0.01, tolerance: 1.0e-8}",
        "identifiability": "{jacobian: true, profile_points: 3}",
        "overlay": "machine/tiny.yaml",
    }
    parts.update(over)
    return "".join(f"{k}: {v}\n" for k, v in parts.items() if v is not None)


def simulated_published(d: Path, files: dict[str, str], calibration: str):
    """Published cells with those of ``calibration``'s training experiments (``files``:
    name -> text, written to ``d``) replaced by the simulation at TRUE_SIGMA."""
    from npmdm_cli.calibration.config import load_calibration
    from npmdm_cli.calibration.objective import Evaluator
    from npmdm_cli.calibration.protocol import published_cells

    for name, text in {**files, "tiny.yaml": calibration}.items():
        (d / name).write_text(text)
    cfg, _ = load_calibration(d / "tiny.yaml")
    ev = Evaluator(cfg, d / "tiny.yaml", d / "scratch")
    cells, n_failed = ev.simulate(ev.train, {"sensor.noise_std_m": TRUE_SIGMA})
    assert n_failed == 0
    pub = published_cells()
    for _, c in cells.iterrows():
        mask = (
            (pub["table"] == c["table"])
            & (pub["controller"] == c["controller"])
            & (pub["metric"] == c["metric"])
        )
        assert mask.sum() == 1
        pub.loc[mask, "value"] = c["simulated"]
    return pub


def write(path: Path, text: str) -> Path:
    path.write_text(textwrap.dedent(text))
    return path
