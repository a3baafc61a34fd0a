"""The report's words on a cross-validated model's conformal band (``bands.json``): the q it
carries is pooled and was scored on no fold; the coverage out of fold is that of the
leave-one-fold-out bands, per fold too; the in-sample coverage is stated beside it, and
compared with it, not presumed to flatter the band."""

from __future__ import annotations

import json

from npmdm_cli.report.model_pages import _band_blocks


def _group(n, inside, width=2.0):
    return {"n": n, "inside": inside, "coverage": inside / n if n else None, "no_band": 0,
            "median_width": width}  # fmt: skip


def _doc(in_sample: tuple[int, int], per_fold=True) -> dict:
    doc = {
        "kind": "conformal",
        "level": 0.8,
        "halfwidth_log10": {"adaptive": 0.14, "baseline": 0.384},
        "groups": {
            "overall": _group(490, in_sample[0]),
            "adaptive": _group(300, 200),
            "high-motion adaptive": _group(136, in_sample[1]),
            "baseline": _group(190, 93),
        },  # fmt: skip
        "out_of_fold": {
            "overall": _group(114, 86, 5.22),
            "adaptive": _group(76, 67),
            "high-motion adaptive": _group(0, 0),
            "baseline": _group(38, 19),
        },  # fmt: skip
        "scored_folds": ["t1617", "t67"],
    }
    if per_fold:
        doc["per_fold"] = {
            "t1617": {"adaptive": {"halfwidth_log10": 0.127, "n": 12, "inside": 3},
                      "baseline": {"halfwidth_log10": 0.398, "n": 6, "inside": 6}},
            "t67": {"adaptive": {"halfwidth_log10": 0.358, "n": 64, "inside": 64},
                    "baseline": {"halfwidth_log10": 0.188, "n": 32, "inside": 13}},
        }  # fmt: skip
    return doc


def _text(tmp_path, doc) -> str:
    path = tmp_path / "bands.json"
    path.write_text(json.dumps(doc))
    return _band_blocks(path, "machine_cv_h3")[0][1]


def test_in_sample_coverage_is_stated_and_compared_with_the_out_of_fold_one(tmp_path):
    text = _text(tmp_path, _doc((293, 34)))
    assert "flatters" not in text
    assert "in-sample (the model was fitted on these cells, banded with the pooled q; " \
        "overall: the machine tables' adaptive and baseline columns, as out of fold): " \
        "coverage 293/490 = 60 % (high-motion adaptive 34/136 = 25 %), below the 75 % " \
        "out of fold." in text  # fmt: skip
    text = _text(tmp_path, _doc((480, 130)))
    assert "coverage 480/490 = 98 % (high-motion adaptive 130/136 = 96 %), above the 75 %" in text


def test_the_pooled_q_is_labelled_and_each_fold_has_its_own(tmp_path):
    text = _text(tmp_path, _doc((293, 34)))
    assert "(adaptive ×/÷1.38, baseline ×/÷2.42) from the cross-validation's out-of-fold " \
        "errors on folds t1617, t67, pooled (the residuals of every scored fold together; not itself scored out " \
        "of fold)." in text  # fmt: skip
    assert "What was scored out of fold is the leave-one-fold-out bands" in text
    assert "coverage 86/114 = 75 %, median band width x5.22" in text
    assert "t1617: adaptive ×/÷1.34 3/12, baseline ×/÷2.50 6/6; t67: adaptive ×/÷2.28 " \
        "64/64, baseline ×/÷1.54 13/32." in text  # fmt: skip
    assert "per fold: not recorded" in _text(tmp_path, _doc((293, 34), per_fold=False))


def test_bands_json_carries_the_per_fold_band_and_what_each_figure_is(tmp_path):
    """``reproduce --model`` writes what the overlay's band record holds, labelled."""
    import pandas as pd

    from npmdm_cli.published.bands import LEAVE_ONE_FOLD_OUT, POOLED
    from npmdm_cli.thesis.bands import write_conformal_bands

    rec = _doc((0, 0))
    band = {"level": 0.8, "halfwidth_log10": rec["halfwidth_log10"],
            "out_of_fold_coverage": rec["out_of_fold"], "per_fold": rec["per_fold"],
            "scored_folds": rec["scored_folds"]}  # fmt: skip
    cells = pd.DataFrame(
        {"experiment": "e", "table": 6, "row": ["1", "2"], "controller": ["dfmrac", "pi_sfc"],
         "metric": "rmse_nm", "published": [10.0, 10.0], "simulated": [11.0, 30.0]}
    )  # fmt: skip
    write_conformal_bands(tmp_path, cells, band, {"name": "m"})
    doc = json.loads((tmp_path / "bands.json").read_text())
    assert doc["per_fold"] == rec["per_fold"] and doc["halfwidth_is"] == POOLED
    assert LEAVE_ONE_FOLD_OUT in doc["out_of_fold_is"]
    text = _band_blocks(tmp_path / "bands.json", "m")[0][1]
    assert "coverage 1/2 = 50 %, below the 75 % out of fold" in text  # 11 in 10 x/÷1.38


def test_the_in_sample_coverage_counts_the_banded_machine_cells_as_out_of_fold(tmp_path):
    """Overall in sample is over the machine tables' adaptive and baseline columns, the
    cells out-of-fold coverage counts: not a simulation table's cells (never banded) nor a
    column without a band, each of which would count as outside."""
    import pandas as pd

    from npmdm_cli.thesis.bands import write_conformal_bands

    rec = _doc((0, 0))
    band = {"level": 0.8, "halfwidth_log10": rec["halfwidth_log10"],
            "out_of_fold_coverage": rec["out_of_fold"], "scored_folds": rec["scored_folds"]}  # fmt: skip
    cells = pd.DataFrame(
        {"experiment": ["e", "e", "s", "e"], "table": [6, 6, 2, 6], "row": ["1", "2", "1", "3"],
         "controller": ["dfmrac", "pi_sfc", "old_mrac", "old_mrac"], "metric": "rmse_nm",
         "published": 10.0, "simulated": [11.0, 11.0, 11.0, 11.0]}
    )  # fmt: skip
    stats = write_conformal_bands(tmp_path, cells, band, {"name": "m"})
    assert (stats["overall"]["n"], stats["overall"]["inside"]) == (2, 2)
    assert stats["overall"]["no_band"] == 0
    text = _band_blocks(tmp_path / "bands.json", "m")[0][1]
    assert "coverage 2/2 = 100 %, above the 75 % out of fold" in text
