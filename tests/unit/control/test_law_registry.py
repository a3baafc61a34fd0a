"""Every registered law, feature and DOB kind has its kernel branch and its packing.

Iterates the registries (``control.laws.MODULES``, ``control.features.FEATURES``,
``control.dob.DOB_KINDS``): each runs a tiny simulation with status ok, each law parameter
changes the result, and a code without a kernel branch ends in ``STATUS_BAD_CODE``. The
law table of ``control.laws``, the README's preset and law lists and docs/architecture.md's
law list are the registries'.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.control import dob as D
from npmdm_cli.control import features as F
from npmdm_cli.control import laws as L
from npmdm_cli.control.features import FEATURES
from npmdm_cli.control.laws import LAW_PARAM_FIELDS, LAWS, MODULES
from npmdm_cli.control.presets import PRESETS
from npmdm_cli.engine import codes as K
from npmdm_cli.engine.inputs import RUN_DTYPE, run_record
from npmdm_cli.study import simulation as S


def _cfg(controller: dict | str, duration_s: float = 0.05, **extra) -> ExperimentConfig:
    """The Section 4.2 set-up, short (friction, noise and every regressor exercised)."""
    return ExperimentConfig(
        duration_s=duration_s,
        sensor={"noise_std_m": 1e-9},
        controllers=[controller],
        reference={"kind": "sine", "amplitude_m": 1e-7, "frequency_hz": 5 / (2 * math.pi)},
        **extra,
    )


def _run(controller: dict | str, **extra) -> S.RunOutput:
    cfg = _cfg(controller, **extra)
    return S.run(S.prepare(cfg, cfg.controllers[0], 0), trace_every=1)


#: A value of each law parameter that changes the result of ``_run`` (with the base keys).
#: A law whose parameter is missing here fails ``test_every_law_parameter_is_listed``.
ALTERED: dict[str, tuple[dict, object]] = {
    "delay_samples": ({"omega": [0.8] * 5}, 3),  # with omega = 0, W(t - tau) drops out
    "sigma": ({}, 1e3),
    "mu": ({}, 1e12),
    "w_max": ({}, 1e-9),
    "epsilon": ({"w_max": 1e-9}, 0.9),
    "e0": ({}, 1e-9),
}


def test_registry_codes_are_unique_and_the_record_has_every_law_field():
    assert sorted(LAWS.values()) == list(range(len(LAWS)))
    assert [m.CODE for m in MODULES] == list(LAWS.values())
    names = [name for name, _ in LAW_PARAM_FIELDS]
    assert len(names) == len(set(names)), "two laws share a parameter name"
    assert set(names) <= set(RUN_DTYPE.names)
    assert sorted(FEATURES.values()) == list(range(len(FEATURES)))
    assert sorted(D.DOB_KINDS.values()) == list(range(len(D.DOB_KINDS)))


@pytest.mark.parametrize("module", MODULES, ids=[m.NAME for m in MODULES])
def test_every_law_has_a_kernel_branch(module):
    """Status ok, and an adaptive law moves W (a missed branch would leave W at w0).

    The law's parameters take their ``ALTERED`` values (the dead zone's default e0 keeps
    the weights at 0 in this set-up, by design)."""
    law = module.NAME
    params = {}
    for name, _ in module.Config.KERNEL_PARAMS:
        params.update(ALTERED[name][0])
        params[name] = ALTERED[name][1]
    out = _run({"preset": "new_mrac", "law": law, **params})
    assert out.status == K.STATUS_OK, out.reason
    moved = np.abs(out.traces["W"][-1] - out.traces["W"][0]).max()
    if law == "none":
        assert moved == 0.0 and np.all(out.traces["u_ad"] == 0.0)
    else:
        assert moved > 0.0, law


def test_every_law_parameter_is_listed():
    assert {name for name, _ in LAW_PARAM_FIELDS} == set(ALTERED)


@pytest.mark.parametrize(
    "law,param", [(m.NAME, name) for m in MODULES for name, _ in m.Config.KERNEL_PARAMS]
)
def test_every_law_parameter_reaches_the_kernel(law, param):
    """A missed packing line would leave the record's field at 0 or its default."""
    base, value = ALTERED[param]
    ctrl = {"preset": "new_mrac", "law": law, **base}
    a = _run(ctrl)
    b = _run({**ctrl, param: value})
    assert a.status == b.status == K.STATUS_OK
    assert not np.array_equal(a.traces["W"], b.traces["W"]), (law, param)


@pytest.mark.parametrize("feature", list(FEATURES))
def test_every_feature_has_a_kernel_branch(feature):
    out = _run({"preset": "new_mrac", "features": [feature], "gains": [1.0]})
    assert out.status == K.STATUS_OK, out.reason
    assert np.isfinite(out.traces["phi"]).all()


@pytest.mark.parametrize("kind", list(D.DOB_KINDS))
def test_every_dob_kind_has_a_kernel_branch(kind):
    out = _run("pi_sfc", dob={"kind": kind})
    assert out.status == K.STATUS_OK, out.reason
    assert (np.abs(out.traces["u_dob"]).max() > 0) == (kind != "none")
    if kind == "snr":  # the controller gets y_hat, not y: u differs from the classical DOB's
        classical = _run("pi_sfc", dob={"kind": "classical"})
        assert not np.array_equal(out.traces["u"], classical.traces["u"])


def _with_run_field(inputs: S.KernelInputs, **fields) -> S.KernelInputs:
    inputs.kernel = inputs.kernel._replace(run=run_record(inputs.kernel.run, **fields))
    return inputs


def test_the_kernel_knows_exactly_the_codes_value_has_a_branch_for():
    """The kernel checks a feature code's range (features.known): every code in it must have
    a branch in features.value, and the first one past it none."""
    value = getattr(F.value, "py_func", F.value)
    known = getattr(F.known, "py_func", F.known)
    probe = (0.3, -0.7, 0.2, 1.5, 0.4, -0.1, 2.0, 1e-3, 2.0, 10.0, 0)
    for code in FEATURES.values():
        assert math.isfinite(value(code, *probe)), code
        assert known(np.array([code]))
    assert F.N_FEATURES == len(FEATURES)
    for bad in (-1, F.N_FEATURES):
        assert math.isnan(value(bad, *probe))
        assert not known(np.array([0, bad]))


@pytest.mark.parametrize(
    "field,value", [("law", 99), ("dob", 7), ("sign", 5)], ids=["law", "dob", "sign"]
)
def test_unknown_codes_end_in_bad_code(field, value):
    cfg = _cfg("new_mrac")
    out = S.run(_with_run_field(S.prepare(cfg, cfg.controllers[0], 0), **{field: value}))
    assert out.status == K.STATUS_BAD_CODE
    assert out.reason == K.STATUS_REASONS[K.STATUS_BAD_CODE] != ""


def test_unknown_feature_code_ends_in_bad_code():
    cfg = _cfg("new_mrac")
    inputs = S.prepare(cfg, cfg.controllers[0], 0)
    law = inputs.kernel.law
    features = law.features.copy()
    features[2] = len(FEATURES)  # one past the last feature
    inputs.kernel = inputs.kernel._replace(law=law._replace(features=features))
    out = S.run(inputs)
    assert out.status == K.STATUS_BAD_CODE and out.samples_done == 0


@pytest.mark.parametrize(
    "controller,key",
    [
        ({"preset": "new_mrac", "sigma": 1e-3}, "sigma"),
        ({"preset": "sigma_mrac", "mu": 1.0}, "mu"),
        ({"preset": "new_mrac", "omega": [0.5] * 5}, "omega"),
        ({"preset": "dfmrac", "law": "integral", "delay_samples": 2}, "delay_samples"),
        ({"preset": "proj_mrac", "e0": 1e-8}, "e0"),
        ({"preset": "deadzone_mrac", "w_max": 1.0}, "w_max"),
    ],
)
def test_a_law_accepts_only_its_own_parameters(controller, key):
    with pytest.raises(ValidationError, match="Extra inputs are not permitted") as info:
        _cfg(controller)
    assert key in str(info.value)


def test_law_override_picks_the_member_of_the_given_law():
    cfg = _cfg({"preset": "new_mrac", "law": "sigma", "sigma": 1e-3})
    ctrl = cfg.controllers[0]
    assert ctrl.law == "sigma" and ctrl.kernel_params() == {"sigma": 1e-3}
    assert ctrl.law_features_gains()[1] == ("x1", "x2", "one", "beta4", "beta5")


def test_config_does_not_load_the_kernel():
    code = (
        "import sys, npmdm_cli.config.schema, npmdm_cli.config.loader\n"
        "bad = [m for m in sys.modules if m.startswith('npmdm_cli.engine.')"
        " and m not in ('npmdm_cli.engine.codes',)]\n"
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_short_arrays_end_in_bad_shape():
    """The loop has no bounds checks: a noise array shorter than r is refused up front."""
    cfg = _cfg("new_mrac")
    inputs = S.prepare(cfg, cfg.controllers[0], 0)
    sig = inputs.kernel.signals
    inputs.kernel = inputs.kernel._replace(signals=sig._replace(noise=sig.noise[:10].copy()))
    out = S.run(inputs)
    assert out.status == K.STATUS_BAD_SHAPE and out.samples_done == 0


def test_run_record_copies_its_base():
    cfg = _cfg("new_mrac")
    rec = S.prepare(cfg, cfg.controllers[0], 0).kernel.run
    new = run_record(rec, n_steps=3)
    assert new["n_steps"] == 3 and rec["n_steps"] != 3


REPO = Path(__file__).resolve().parents[3]
README = REPO / "README.md"


def _law_table_rows(doc: str) -> list[tuple[str, int, str]]:
    """``(law, code, module)`` of each row of the RST table in ``control.laws``'s docstring."""
    rule = re.compile(r"^=+(  =+)+$")
    lines = doc.splitlines()
    edges = [i for i, line in enumerate(lines) if rule.match(line)]
    assert len(edges) == 3, "the law table: a header rule, a header and closing rule"
    rows = []
    for line in lines[edges[1] + 1 : edges[2]]:
        name, code, *_, module = line.split()
        rows.append((name, int(code), module.strip("`")))
    return rows


def test_the_law_table_of_the_laws_package_is_the_registry():
    assert _law_table_rows(L.__doc__) == [
        (m.NAME, m.CODE, m.__name__.rsplit(".", 1)[1]) for m in MODULES
    ]


def test_the_readme_lists_every_preset_of_the_registry():
    """The README's preset list, in registry order."""
    text = README.read_text()
    listed = re.search(r"Controllers are presets \(`([^`]*)`", text)
    assert listed, "README: 'Controllers are presets (`...`' not found"
    assert re.split(r",\s*", listed.group(1).strip()) == list(PRESETS)


@pytest.mark.parametrize("doc", ["README.md", "docs/architecture.md"])
def test_the_package_maps_list_every_law_of_the_registry(doc):
    """The package map's law list in the README and in docs/architecture.md, in registry
    order."""
    text = (REPO / doc).read_text()
    laws = re.search(r"`laws/` \(one module per law: ([^;]*);", text)
    assert laws, f"{doc}: the package map's `laws/` entry not found"
    assert re.findall(r"`(\w+)`", laws.group(1)) == [m.NAME for m in MODULES]


def test_every_preset_names_a_registered_law_and_features():
    for name, (law, features, gains, omega) in PRESETS.items():
        assert law in LAWS, name
        assert set(features) <= set(FEATURES) and len(gains) == len(features), name
        assert (omega is not None) == (law == "derivative_free"), name
