"""``scenario_hash`` serialises each scenario once for all its controllers: the same hash."""

from __future__ import annotations

from npmdm_cli.study import records as R
from npmdm_cli.study.matrix import content_hash, expand

RAW = {
    "name": "t",
    "duration_s": 0.05,
    "controllers": ["pi_sfc", "new_mrac"],
    "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    "sweep": {"product": {"reference.amplitude_m": [1e-6, 2e-6]}},
}


def _unmemoized(run_) -> str:
    scenario = run_.scenario.model_dump(mode="json", exclude=R._NOT_COMPUTED_FROM)
    return content_hash({"scenario": scenario, "controller": run_.ctrl.model_dump(mode="json")})


def test_the_hash_is_the_unmemoized_hash() -> None:
    runs = expand(RAW, "t.yaml")
    assert len(runs) == 4
    hashes = [R.scenario_hash(r) for r in runs]
    assert hashes == [_unmemoized(r) for r in runs]
    assert len(set(hashes)) == 4
    assert [R.scenario_hash(r) for r in reversed(runs)] == hashes[::-1]


def test_json_key_is_the_models_json() -> None:
    from npmdm_cli.util.memo import json_key

    runs = expand(RAW, "t.yaml")
    for r in runs:
        for model in (r.scenario.reference, r.scenario.estimator, r.scenario.plant.resolved()):
            assert json_key(model) == model.model_dump_json()
            assert json_key(model) == model.model_dump_json()  # the memo's answer
    a, b = (r.scenario.reference for r in runs[::2])
    assert json_key(a) != json_key(b)  # two amplitudes
