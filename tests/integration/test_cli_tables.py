"""``presets`` and ``models`` tables: which gain is which, the PI-SFC's design, -q, width.

A feature that appears twice (the DFMRAC un's ``x1`` and ``x2``, in ``beta_s`` and in
``x~``) is labelled with its part of ``u_ad``; ``presets pi_sfc`` names its nominal design;
hints go with ``-q``; tables fit ``COLUMNS`` and are plain, without trailing spaces, when
piped.
"""

from __future__ import annotations

import re

import pytest
from helpers import cli  # noqa: I001

from npmdm_cli.cli.models import fitted_text
from npmdm_cli.cli.presets import feature_parts
from npmdm_cli.cli.tables import table_text
from npmdm_cli.control.presets import PRESETS


def _feature_rows(output: str) -> list[tuple[str, str, str]]:
    """(feature, part, gain) of a ``presets NAME`` table."""
    return re.findall(r"^(\w+)\s+(\S+: .*?\))\s+(\S+)", output, re.M)


def test_dfmrac_un_labels_each_repeated_feature_with_its_part():
    result = cli("presets", "dfmrac_un")
    assert result.exit_code == 0, result.output
    rows = _feature_rows(result.output)
    assert len(rows) == len(PRESETS["dfmrac_un"][1]) == 11
    assert len({(f, p) for f, p, _ in rows}) == 11  # x1, x2 twice, told apart by their part
    parts = {f: [p for g, p, _ in rows if g == f] for f in ("x1", "x2", "x_i", "r")}
    assert [p.split(":")[0] for p in parts["x1"]] == ["beta_s", "x~"]
    assert parts["x_i"][0].startswith("x~") and parts["r"][0].startswith("Y~")


@pytest.mark.parametrize(
    ("features", "parts"),
    [
        (["x1", "x2", "one", "beta4", "beta5"], ["beta_s"] * 5),
        (["x1", "x2", "one", "beta4", "beta5", "u_n"], ["beta_s"] * 5 + ["u_n"]),
        (
            list(PRESETS["dfmrac_un"][1]),
            ["beta_s"] * 5 + ["x~"] * 3 + ["Y~"] * 3,
        ),
        (list(PRESETS["taylor_mrac"][1]), ["taylor"] * 6),
    ],
)
def test_feature_parts_follow_eq_39_77_and_184(features, parts):
    assert feature_parts(features) == parts


def test_pi_sfc_says_no_adaptive_law_and_shows_its_nominal_design():
    result = cli("presets", "pi_sfc")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "no adaptive law" in text
    assert "Q_lqr = diag(1e8, 1000, 4e13)" in text and "R_lqr = 10" in text
    assert "1000 rad/s" in text and "feature" not in text  # no empty table


@pytest.mark.parametrize("args", [["presets"], ["presets", "dfmrac"]])
def test_quiet_silences_the_presets_hints(args):
    loud, quiet = cli(*args), cli(*args, "-q")
    assert loud.exit_code == quiet.exit_code == 0
    assert "npmdm presets NAME" in loud.output or "override in a controller" in loud.output
    assert "override in a controller" not in quiet.output
    assert "npmdm presets NAME" not in quiet.output
    assert quiet.output.splitlines()[0] == loud.output.splitlines()[0]


def test_piped_presets_are_plain_one_line_per_preset_without_padding(monkeypatch):
    monkeypatch.delenv("COLUMNS", raising=False)
    result = cli("presets")
    lines = result.output.splitlines()
    assert all(line == line.rstrip() for line in lines)
    assert not set("─━│┃") & set(result.output)
    for name in PRESETS:
        assert sum(1 for line in lines if line.split(" ", 1)[0] == name) == 1


@pytest.mark.parametrize("command", [["presets"], ["presets", "dfmrac_un"], ["models"]])
def test_tables_fit_columns(monkeypatch, command):
    monkeypatch.setenv("COLUMNS", "80")
    result = cli(*command)
    assert result.exit_code == 0, result.output
    assert max(len(line) for line in result.output.splitlines()) <= 80, result.output
    assert all(line == line.rstrip() for line in result.output.splitlines())


def test_table_text_keeps_name_columns_whole_and_wraps_the_rest():
    text = table_text(None, ["name", "text"], [["a_long_name", "one two three four five"]],
                      width=24)  # fmt: skip
    assert text.splitlines()[1].startswith("a_long_name")
    assert all(len(line) <= 24 for line in text.splitlines())
    assert "five" in text and "a_long_" not in text.replace("a_long_name", "")


@pytest.mark.parametrize(
    ("training", "text"),
    [
        (["a: Tables 4, 5 (pi_sfc)", "b: Tables 6, 7 (pi_sfc)", "c: Tables 14, 15 (pi_sfc)"],
         "Tables 4-7, 14/15 (pi_sfc), p protocol"),
        (["a: Tables 2 (old_mrac)", "b: Tables 13 (mrac_un)"],
         "Table 2 (old_mrac); Table 13 (mrac_un), p protocol"),
    ],
)  # fmt: skip
def test_models_describes_a_fit_in_the_reports_words(training, text):
    """Tables in the thesis's pairs ("14/15"), one group per set of columns, as the report."""
    assert fitted_text(training, "p") == text


def test_models_has_a_header_and_human_folds_and_no_status_that_repeats_the_name():
    result = cli("models")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[1].split()[:2] == ["model", "status"]
    assert "t1617" not in result.output and "Tables 16/17" in result.output
    sim = next(line for line in lines if line.startswith("thesis_simulation"))
    assert sim.split()[1] == "simulation"


def test_brackets_in_a_cell_are_text_not_markup() -> None:
    from npmdm_cli.cli.tables import table_text

    text = table_text("[title]", ["a", "b"], [["[x1, x2, one]", "w=[b] and [bold]z"]], width=None)
    assert "[x1, x2, one]" in text and "w=[b] and [bold]z" in text and "[title]" in text
