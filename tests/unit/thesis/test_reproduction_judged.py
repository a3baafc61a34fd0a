"""``npmdm reproduce``'s printed verdicts and ``reproduction.csv`` judge only the
experiments run as the catalogue gives them (the rule of :mod:`npmdm_cli.published.judged`)."""

from __future__ import annotations

import json

from npmdm_cli.thesis.reproduction import write_reproduction

COMPARISON = (
    "table,row,controller,metric,published,simulated,ratio,row_value\n"
    "2,old MRAC,old_mrac,rmse_nm,0.046,0.0464549,1.00989,\n"
)
CLAIMS = "claim,source,published,simulated,criterion,holds,at_least,note\n"


def _experiment(root, name, **manifest):
    d = root / name
    d.mkdir()
    (d / "comparison.csv").write_text(COMPARISON)
    record = {"experiment": name, "overrides": [], "model": {"name": "nominal"}, **manifest}
    (d / "manifest.json").write_text(json.dumps(record))


def test_a_tuned_experiment_is_left_out_of_the_verdict_and_named(tmp_path):
    _experiment(tmp_path, "table02_sine_sim")
    _experiment(tmp_path, "sine_sweep", controller_overlay="mytuned")
    (tmp_path / "claims.csv").write_text(CLAIMS)
    frame, lines = write_reproduction(
        tmp_path, ["table02_sine_sim", "sine_sweep"], tmp_path / "claims.csv", True
    )
    assert list(frame["experiment"].unique()) == ["table02_sine_sim"]
    assert lines["summary"][0] == (
        "not judged: sine_sweep ran with the tuned controller mytuned (--controller-overlay)"
    )
    assert any("old_mrac" in line for line in lines["rows"])  # the judged one's row


def test_the_catalogue_as_given_is_judged_whole(tmp_path):
    _experiment(tmp_path, "table02_sine_sim")
    (tmp_path / "claims.csv").write_text(CLAIMS)
    frame, lines = write_reproduction(tmp_path, ["table02_sine_sim"], tmp_path / "claims.csv", True)
    assert len(frame) == 1
    assert not any(line.startswith("not judged") for line in lines["rows"])


def test_nothing_judged_says_so(tmp_path):
    _experiment(tmp_path, "table02_sine_sim", overrides=["duration_s=0.5"])
    (tmp_path / "claims.csv").write_text(CLAIMS)
    frame, lines = write_reproduction(tmp_path, ["table02_sine_sim"], tmp_path / "claims.csv", True)
    assert frame.empty
    assert lines["summary"][:2] == [
        "not judged: table02_sine_sim ran with --set duration_s=0.5",
        "published vs simulated (ratio = simulated / published):",
    ]
    assert "  none: every experiment run is left out (above)" in lines["summary"]


def test_each_claim_line_carries_its_bar_and_a_left_out_claim_says_not_judged():
    import pandas as pd

    from npmdm_cli.thesis.reproduction import claim_rows

    claims = pd.DataFrame(
        [
            {"claim": "A beats B", "criterion": "A < 0.8 B", "holds": True, "at_least": True,
             "note": ""},
            {"claim": "C beats D", "criterion": "", "holds": None, "at_least": None,
             "note": "not judged: t89 ran with --set duration_s=2.0"},
            {"claim": "E beats F", "criterion": "", "holds": None, "at_least": None,
             "note": "not run: needs t1819"},
            {"claim": "G as H", "criterion": "G ~ H", "holds": True, "at_least": True,
             "note": "simulated: G and H differ by 1e-05"},
        ]
    )  # fmt: skip
    assert claim_rows(claims) == [
        "  holds         A beats B [bar: A < 0.8 B]",
        "  not judged    C beats D (t89 ran with --set duration_s=2.0)",
        "  not run       E beats F (needs t1819)",
        "  holds         G as H [bar: G ~ H] (simulated: G and H differ by 1e-05)",
    ]


def test_nothing_judged_still_writes_a_reproduction_that_reads_back(tmp_path):
    import pandas as pd

    _experiment(tmp_path, "table02_sine_sim", controller_overlay="mytuned")
    (tmp_path / "claims.csv").write_text(CLAIMS)
    write_reproduction(tmp_path, ["table02_sine_sim"], tmp_path / "claims.csv", True)
    back = pd.read_csv(tmp_path / "reproduction.csv")
    assert back.empty and {"experiment", "table", "ratio"} <= set(back.columns)
