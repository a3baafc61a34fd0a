"""Anti-windup of the nominal integrator ``x_I``: hand-computed samples, off is the thesis.

The workload is a 0.1 mm step from rest without noise or DOB: the PI-SFC's first ``u_c`` is
``K~_f[0] r = 2.08`` against the limit 0.75, so ``u`` sits on the limit for a few ms and the
thesis's integrator winds up (a 38 % overshoot). With the DOB off and no adaptive law,
``u_c = u_n`` of the trace and ``e_k = r - y``, so every sample's ``x_I`` update can be
checked against the equations of :mod:`npmdm_cli.control.anti_windup`.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import anti_windup as AW
from npmdm_cli.engine import inputs as I
from npmdm_cli.engine.codes import STATUS_BAD_CODE
from npmdm_cli.study import simulation as S
from npmdm_cli.study.experiment import load_config
from npmdm_cli.study.matrix import validate

STEP = {
    "duration_s": 0.03,
    "sensor": {"noise_std_m": 0.0},
    "dob": {"kind": "none"},
    "reference": {"kind": "constant", "value_m": 1e-4},
    "metrics": {"window_s": (0.0, None)},
}
TS = 1e-4  # the default sample time
HI = 0.75  # the default upper limit


def _run(
    controller: dict | str, extra: dict | None = None, **top
) -> tuple[S.KernelInputs, S.RunOutput]:
    cfg = ExperimentConfig(**{**(extra or STEP), **top, "controllers": [controller]})
    inputs = S.prepare(cfg, cfg.controllers[0], 3)
    return inputs, S.run(inputs, trace_every=1)


def _pi(aw: dict | None) -> dict:
    return {"preset": "pi_sfc"} if aw is None else {"preset": "pi_sfc", "anti_windup": aw}


# ---- the equations by hand ------------------------------------------------------------------


def test_back_calculation_gain_by_hand():
    # k~_I = -2e6 (Eq. 17), Ts = 1e-4: k_aw = 0.5 / (1e-4 * 2e6) = 2.5e-3
    assert AW.back_calculation_gain(0.5, TS, -2e6) == pytest.approx(2.5e-3, rel=1e-15)
    assert AW.back_calculation_gain(1.0, TS, 0.0) == 0.0  # no integral gain, no correction


@pytest.mark.parametrize(
    ("u", "u_c", "e", "held"),
    [
        (0.75, 2.0, 1e-4, True),  # clipped above, e > 0 raises u_c further (k_I e > 0)
        (0.75, 2.0, -1e-5, False),  # clipped above, the error has turned: integrate
        (-0.4, -1.0, -1e-4, True),  # clipped below, e < 0 lowers u_c further
        (-0.4, -1.0, 1e-4, False),
        (0.5, 0.5, 1e-4, False),  # not clipped
    ],
)
def test_clamp_by_hand(u, u_c, e, held):
    got = AW.integrate(3e-8, e, TS, u, u_c, AW.CLAMP, -2e6, 0.0)
    assert got == (3e-8 if held else 3e-8 + TS * e)
    assert AW.integrate(3e-8, e, TS, u, u_c, AW.NONE, -2e6, 0.0) == 3e-8 + TS * e


def test_back_calculation_by_hand():
    # 3e-8 + 1e-4 (1e-4 + 2.5e-3 (0.75 - 2.0)) = 3e-8 + 1e-4 (1e-4 - 3.125e-3) = -2.725e-7
    got = AW.integrate(3e-8, 1e-4, TS, 0.75, 2.0, AW.BACK_CALCULATION, -2e6, 2.5e-3)
    assert got == pytest.approx(-2.725e-7, rel=1e-12)
    unclipped = AW.integrate(3e-8, 1e-4, TS, 0.5, 0.5, AW.BACK_CALCULATION, -2e6, 2.5e-3)
    assert unclipped == 3e-8 + TS * 1e-4


# ---- the kernel against them ----------------------------------------------------------------


def test_the_first_sample_by_hand():
    """k = 0: y = v = x_I = 0, so u_c = K~_f[0] r, u = 0.75 and e_0 = r = 1e-4."""
    xi1 = {}
    for kind, gain in [("none", 1.0), ("clamp", 1.0), ("back_calculation", 0.5)]:
        inputs, out = _run(_pi({"kind": kind, "gain": gain}))
        kf0, k_i = inputs.kernel.nominal.kf_tilde[0], inputs.kernel.nominal.k_tilde[2]
        assert k_i == pytest.approx(-2e6, rel=1e-12)
        assert out.traces["u_n"][0] == kf0 * 1e-4 > 2.0 and out.traces["u"][0] == HI
        assert out.traces["x_i"][0] == 0.0
        xi1[kind] = out.traces["x_i"][1]
    assert xi1["none"] == TS * 1e-4  # 1e-8: the thesis winds up
    assert xi1["clamp"] == 0.0  # held
    # 1e-4 (1e-4 + 0.5 / (1e-4 * 2e6) (0.75 - 2.0835)) = -3.2337e-7
    u_c = inputs.kernel.nominal.kf_tilde[0] * 1e-4
    assert xi1["back_calculation"] == pytest.approx(1e-4 * (1e-4 + 2.5e-3 * (HI - u_c)), rel=1e-12)
    assert xi1["back_calculation"] == pytest.approx(-3.2337e-7, rel=1e-4)


def _recurrence(inputs: S.KernelInputs, out: S.RunOutput, kind: str, gain: float) -> int:
    """Every sample's x_I[k+1] from the trace, exactly; returns the samples held or corrected."""
    t = out.traces
    u, u_c, e, xi = t["u"], t["u_n"], t["r"] - t["y"], t["x_i"]
    assert not t["u_ad"].any() and not t["u_dob"].any()  # u_c = u_n
    k_i = inputs.kernel.nominal.k_tilde[2]
    k_aw = -gain / (TS * k_i)
    active = 0
    for k in range(xi.size - 1):
        if kind == "clamp":
            held = u[k] != u_c[k] and (u_c[k] - u[k]) * k_i * e[k] < 0.0
            want = xi[k] if held else xi[k] + TS * e[k]
        else:
            held = u[k] != u_c[k]
            want = xi[k] + TS * (e[k] + k_aw * (u[k] - u_c[k]))
        assert xi[k + 1] == want, k
        active += held
    return active


@pytest.mark.parametrize(("kind", "gain"), [("clamp", 1.0), ("back_calculation", 0.3)])
def test_every_sample_follows_the_equation(kind, gain):
    inputs, out = _run(_pi({"kind": kind, "gain": gain}))
    assert _recurrence(inputs, out, kind, gain) >= 5
    if kind == "clamp":  # from rest, held at 0 for as long as u rides the limit
        n_top = int(np.argmax(out.traces["u"] < HI))
        assert n_top >= 5 and not out.traces["x_i"][: n_top + 1].any()


@pytest.mark.parametrize(("kind", "gain"), [("clamp", 1.0), ("back_calculation", 1.0)])
def test_anti_windup_cuts_the_step_overshoot(kind, gain):
    _, thesis = _run(_pi(None))
    _, aw = _run(_pi({"kind": kind, "gain": gain}))
    peak = {name: o.traces["y"].max() / 1e-4 - 1.0 for name, o in [("t", thesis), ("a", aw)]}
    assert peak["t"] > 0.3 and peak["a"] < 0.7 * peak["t"]


def test_an_unknown_code_ends_the_run_in_the_kernel():
    inputs, _ = _run(_pi(None))
    bad = inputs.kernel._replace(run=I.run_record(inputs.kernel.run, anti_windup=3))
    out = S.run(dataclasses.replace(inputs, kernel=bad))
    assert out.status == STATUS_BAD_CODE and out.samples_done == 0


# ---- off is the thesis ----------------------------------------------------------------------

SINE = {**STEP, "reference": {"kind": "sine", "amplitude_m": 1e-3, "frequency_hz": 5.0}}


@pytest.mark.parametrize("preset", ["pi_sfc", "dfmrac", "of_dfmrac"])
@pytest.mark.parametrize("extra", [STEP, SINE], ids=["step", "sine"])
def test_kind_none_is_the_thesis_bit_for_bit(preset, extra):
    extra = {**extra, "dob": {"kind": "classical"}, "sensor": {"noise_std_m": 1e-9}}
    _, base = _run(preset, extra)
    _, off = _run({"preset": preset, "anti_windup": {"kind": "none", "gain": 1.7}}, extra)
    _, dflt = _run(preset, extra, controller_defaults={preset: {"anti_windup": {}}})
    _, on = _run({"preset": preset, "anti_windup": {"kind": "clamp"}}, extra)
    for o in (off, dflt):
        assert (o.status, o.samples_done) == (base.status, base.samples_done)
        np.testing.assert_array_equal(o.e, base.e)
        np.testing.assert_array_equal(o.w_final, base.w_final)
        for name, trace in base.traces.items():
            np.testing.assert_array_equal(o.traces[name], trace, err_msg=name)
    if extra is STEP or preset == "pi_sfc":  # the step saturates u: clamp changes the run
        assert not np.array_equal(on.traces["x_i"], base.traces["x_i"])


# ---- the config -----------------------------------------------------------------------------


def test_own_setting_beats_the_presets_default():
    cfg = ExperimentConfig(
        **STEP,
        controllers=[
            "pi_sfc",
            {"preset": "pi_sfc", "name": "own", "anti_windup": {"kind": "back_calculation"}},
            "dfmrac",
        ],
        controller_defaults={"pi_sfc": {"anti_windup": {"kind": "clamp", "gain": 0.4}}},
    )
    recs = [S.prepare(cfg, c, 1).kernel.run for c in cfg.controllers]
    assert [int(r["anti_windup"]) for r in recs] == [AW.CLAMP, AW.BACK_CALCULATION, AW.NONE]
    assert [float(r["aw_gain"]) for r in recs] == [0.4, 1.0, 1.0]


ROOT = Path(__file__).resolve().parents[3]


def test_the_gain_is_a_dotted_path():
    path = ROOT / "configs" / "table02_sine_sim.yaml"
    sets = ["controllers.0.anti_windup.kind=back_calculation", "controllers.0.anti_windup.gain=2"]
    raw, lines, _ = load_config(path, sets)
    ctrl = validate(raw, str(path), lines).controllers[0]
    assert (ctrl.anti_windup.kind, ctrl.anti_windup.gain) == ("back_calculation", 2.0)
    raw, lines, _ = load_config(path, ["controller_defaults.new_mrac.anti_windup.kind=clamp"])
    cfg = validate(raw, str(path), lines)
    codes = [int(S.prepare(cfg, c, 1).kernel.run["anti_windup"]) for c in cfg.controllers]
    assert [c.preset for c in cfg.controllers] == ["old_mrac", "new_mrac", "dfmrac"]
    assert codes == [AW.NONE, AW.CLAMP, AW.NONE]


@pytest.mark.parametrize(
    ("value", "key"),
    [
        ("anti_windup.kind=windup", "anti_windup.kind"),
        ("anti_windup.gain=0", "anti_windup.gain"),
        ("anti_windup.gain=3", "anti_windup.gain"),
        ("anti_windup.kidn=clamp", "kidn"),
    ],
)
def test_a_bad_setting_is_one_line_and_exit_2(value, key):
    path = ROOT / "configs" / "table02_sine_sim.yaml"
    res = CliRunner().invoke(
        app, ["run", str(path), "--dry-run", "--set", f"controllers.0.{value}"]
    )
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and key in lines[0] and "Traceback" not in res.output, res.output
