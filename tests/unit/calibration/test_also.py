"""``also``: one free number set at several config paths (and written at each in the overlay)."""

from __future__ import annotations

import pytest
from calibration_helpers import calibration_yaml

from npmdm_cli.calibration.config import load_calibration, with_also
from npmdm_cli.calibration.objective import Evaluator
from npmdm_cli.config.errors import ConfigError

ALSO = (
    "\n  controller_defaults.new_mrac.gain_scale: {bounds: [0.5, 2.0], scale: log, initial: 1.0,"
    " also: [controller_defaults.dfmrac.gain_scale]}"
)


def test_also_sets_every_path_in_every_run(workdir):
    (workdir / "tiny.yaml").write_text(calibration_yaml(parameters=ALSO))
    cfg, _ = load_calibration(workdir / "tiny.yaml")
    ev = Evaluator(cfg, workdir / "tiny.yaml", workdir / "scratch")
    got = ev.values_for(ev.train[0], {"controller_defaults.new_mrac.gain_scale": 1.7})
    assert got["controller_defaults.new_mrac.gain_scale"] == 1.7
    assert got["controller_defaults.dfmrac.gain_scale"] == 1.7
    assert with_also(cfg, {"controller_defaults.new_mrac.gain_scale": 1.7}) == {
        "controller_defaults.new_mrac.gain_scale": 1.7,
        "controller_defaults.dfmrac.gain_scale": 1.7,
    }


@pytest.mark.parametrize(
    ("also", "message"),
    [
        ("[controller_defaults.dfmrac.gain_scal]", "unknown key 'gain_scal'"),
        ("[controller_defaults.new_mrac.gain_scale]", "set elsewhere already"),
        ("[sensor.noise_std_m]", "set elsewhere already"),
    ],
)
def test_bad_also_is_one_line(workdir, also, message):
    bad = ALSO.replace("[controller_defaults.dfmrac.gain_scale]", also)
    extra = "\n  sensor.noise_std_m: {bounds: [1.0e-10, 3.0e-9], scale: log}"
    (workdir / "tiny.yaml").write_text(calibration_yaml(parameters=bad + extra))
    with pytest.raises(ConfigError) as err:
        load_calibration(workdir / "tiny.yaml")
    assert len(err.value.problems) == 1 and message in err.value.problems[0]
