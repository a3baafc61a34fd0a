"""`npmdm run --set` then `npmdm report`: the overridden run is listed apart, never judged."""

from __future__ import annotations

from helpers import REPO, assert_no_traceback, cli, run_ok  # noqa: I001  (tests/integration/helpers.py)


def test_cli_run_with_set_is_not_judged(tmp_path) -> None:
    config = REPO / "configs" / "table02_sine_sim.yaml"
    run_ok(config, tmp_path / "short", "--set", "duration_s=0.5", "--set", "traces.save=false")
    result = cli("report", tmp_path)
    assert_no_traceback(result)
    assert result.exit_code == 0, result.output
    verdict = (tmp_path / "report.md").read_text().split("## Reproduction")[0]
    # --set traces.save=false changes no metric but is an override all the same
    assert "not judged: table02_sine_sim ran with --set duration_s=0.5" in verdict
    assert "Not reproduced under" not in verdict and "Reproduced under" not in verdict
    claims = (tmp_path / "report.md").read_text().split("## The thesis's claims")[1]
    assert "table02_sine_sim" not in claims.split("## Experiments")[0]
