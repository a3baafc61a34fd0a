"""The README's code runs: its Python blocks, its first commands and its config example.

Each block is taken from README.md itself, so an edit of the README that breaks a command
fails here. The commands run in a temporary folder with ``configs`` linked to the checkout's;
the long ones are shortened the way a user would try them first (``--set duration_s=1.5`` on
``run``, ``--only 2`` on ``reproduce``) and that is the only change made to them.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text()


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def _workdir(tmp_path: Path) -> Path:
    (tmp_path / "configs").symlink_to(REPO / "configs")
    return tmp_path


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(REPO)}


def _npmdm(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", *args],
        cwd=cwd,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=900,
    )


def test_the_readme_is_a_front_door_of_at_most_250_lines():
    """The rest belongs in docs/ (the README links each page)."""
    assert len(README.splitlines()) <= 250


def test_the_readme_has_the_blocks_these_tests_run():
    assert len(_blocks("python")) >= 1
    assert any("npmdm run configs/" in b for b in _blocks("bash"))
    assert any(b.lstrip().startswith("# my_sine.yaml") for b in _blocks("yaml"))


def test_every_python_block_runs(tmp_path):
    cwd = _workdir(tmp_path)
    for code in _blocks("python"):
        result = subprocess.run(
            [sys.executable, "-c", code],
            cwd=cwd,
            env=_env(),
            capture_output=True,
            text=True,
            timeout=900,
        )
        assert result.returncode == 0, result.stderr[-2000:]
        assert "rmse_nm" in result.stdout  # the runs frame was printed


def _first_commands() -> list[list[str]]:
    block = next(b for b in _blocks("bash") if "npmdm run configs/" in b)
    out = []
    for line in block.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("npmdm "):
            out.append(shlex.split(line)[1:])
    return out


def test_the_first_commands_run_in_order(tmp_path):
    cwd = _workdir(tmp_path)
    commands = _first_commands()
    assert [c[0] for c in commands] == ["run", "report", "reproduce"]
    for args in commands:
        if args[0] == "run":
            args = [*args, "--set", "duration_s=1.5"]
        if args[0] == "reproduce":
            args = [*args, "--only", "2"]
        result = _npmdm(args, cwd)
        assert result.returncode == 0, (args, result.stdout[-1500:], result.stderr[-1500:])
    assert (cwd / "results" / "sine_sweep" / "runs.csv").is_file()
    assert (cwd / "results" / "report.html").is_file()
    assert "reproduced" in result.stdout  # reproduce prints a verdict per table


def test_the_config_example_validates_and_takes_the_override(tmp_path):
    cwd = _workdir(tmp_path)
    example = next(b for b in _blocks("yaml") if b.lstrip().startswith("# my_sine.yaml"))
    (cwd / "my_sine.yaml").write_text(example)
    result = _npmdm(["validate", "my_sine.yaml"], cwd)
    assert result.returncode == 0, result.stdout + result.stderr
    line = next(
        ln for ln in README.splitlines() if "npmdm run my_sine.yaml --set controllers.1.gains" in ln
    )
    args = shlex.split(re.search(r"`(npmdm run my_sine\.yaml[^`]*)`", line).group(1))[1:]
    args = ["validate" if a == "run" else a for a in args]
    result = _npmdm(args, cwd)
    assert result.returncode == 0, result.stdout + result.stderr
    resolved = _npmdm(["validate", "my_sine.yaml", "--resolved", *args[2:]], cwd)
    assert resolved.returncode == 0
    assert re.search(r"gains:\s*\n\s*- 1\.0\s*\n\s*- 1\.0", resolved.stdout) or (
        "gains: [1.0, 1.0, 1.0, 1.0, 1.0]" in resolved.stdout
    ), resolved.stdout[-3000:]


@pytest.mark.parametrize("page", re.findall(r"\]\((docs/[^)#]+)\)", README))
def test_every_docs_link_exists(page):
    assert (REPO / page).is_file(), page


def _relative_links(page: Path) -> list[str]:
    """The targets of the page's relative markdown links, without their #anchors."""
    targets = (m.split("#")[0] for m in re.findall(r"\]\(([^)\s]+)\)", page.read_text()))
    return [t for t in targets if t and not re.match(r"[a-z]+:", t)]


@pytest.mark.parametrize(
    "page",
    ["README.md", *(str(p.relative_to(REPO)) for p in sorted(REPO.glob("docs/*.md"))),
     *(str(p.relative_to(REPO)) for p in sorted(REPO.glob("research/*.md")))],
)  # fmt: skip
def test_every_relative_link_of_the_docs_and_the_research_record_resolves(page):
    missing = [
        t for t in _relative_links(REPO / page) if not (REPO / page).parent.joinpath(t).exists()
    ]
    assert not missing, f"{page} links to missing {missing}"


def test_the_nominal_column_of_what_reproduces_is_the_committed_expectation():
    """README "What reproduces": each nominal cell is the verdict of the catalogue's committed
    expectation (what `npmdm reproduce --check` holds the runs to), so the table cannot drift
    from what the code computes. The model columns come from `npmdm reproduce --model M`."""
    import pandas as pd

    from npmdm_cli.published.verdicts import table_verdicts, verdict_cell

    expected = REPO / "npmdm_cli" / "thesis" / "catalogue" / "expected" / "reproduction.csv"
    verdicts = table_verdicts(pd.read_csv(expected, dtype={"row": str}))
    metric = {"max_error_nm": "max error", "rmse_nm": "RMSE"}
    rows = {
        (int(r["table"]), metric[r["metric"]]): (int(r["cells"]), verdict_cell(r))
        for _, r in verdicts.iterrows()
    }
    shown = {}
    for line in README.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 7 and cells[0].isdigit():
            shown[(int(cells[0]), cells[1])] = (int(cells[2]), cells[3])
    assert shown == rows
