"""The estimator on the simulated plant: configs/identify_friction.yaml recovers Table 10.

Reference values: thesis Table 10 (Appendix A.1), F_c = 2.5 N, F_s = 5 N, sigma = 1 N s/m,
v_s = delta = 0.2. The simulated plant uses the exact sign (see the config's comments).
Measured (README): noise-free all within 0.01 %; under 1 nm noise, over seven noise
realisations (seeds 0-5 and the runner's), F_c within 0.91 %, F_s 0.02 %, v_s 6.2 %,
delta 0.28 %, F_v 4.2 %, and every 95 % interval covered Table 10. The stated band, tested
below: 2 % for F_c, 1 % for F_s and delta, 10 % for v_s and F_v.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npmdm_cli.identification.experiment import force_headroom, identify_config
from npmdm_cli.identification.stribeck import PARAMETERS
from npmdm_cli.study.experiment import load_config
from npmdm_cli.study.matrix import validate

CONFIG = Path(__file__).resolve().parents[3] / "configs" / "identify_friction.yaml"
TABLE10 = {"F_c": 2.5, "F_s": 5.0, "v_s": 0.2, "delta": 0.2, "F_v": 1.0}


def config(sets=None):
    raw, lines, _ = load_config(CONFIG, sets)
    return validate(raw, str(CONFIG), lines)


@pytest.fixture(scope="module")
def noise_free():
    return identify_config(config())


@pytest.fixture(scope="module")
def noisy():
    return identify_config(config(["sensor.noise_std_m=1e-9"]), noise_seed=0)


def test_stroke_leaves_headroom_for_the_static_friction() -> None:
    # 0.75 * 9 N - 350 N/m * 5.25 mm = 4.9125 N = 350 N/m * 3.75 mm + 0.4 * 9 N
    assert force_headroom(config()) == pytest.approx(4.9125, rel=1e-9)


def test_noise_free_recovery_within_5_percent(noise_free) -> None:
    fit, forces = noise_free
    for name, true in TABLE10.items():
        assert fit.value(name) == pytest.approx(true, rel=0.05), name
    assert forces.stiffness_N_per_m == pytest.approx(350.0, rel=1e-3)
    assert fit.r2_shape > 0.999999
    # the stick-slip levels (below ~0.14 mm/s) are rejected, the others used
    seg = forces.segments
    assert (~seg["used"]).sum() >= 4
    assert np.abs(seg.loc[seg["used"], "velocity_m_s"]).min() > 1.2e-4


def test_noisy_recovery_within_the_stated_band(noisy) -> None:
    fit, _ = noisy
    band = {"F_c": 0.02, "F_s": 0.01, "delta": 0.01, "v_s": 0.10, "F_v": 0.10}
    for name, rel in band.items():
        assert fit.value(name) == pytest.approx(TABLE10[name], rel=rel), name
    names = [p[0] for p in PARAMETERS]
    for name in ("F_c", "F_s", "v_s", "delta", "F_v"):  # intervals cover Table 10
        i = names.index(name)
        assert fit.ci_low[i] <= TABLE10[name] <= fit.ci_high[i], name
