"""The ``npmdm`` command keeps click/typer habits, and its help agrees with the README.

Global flags before or after the subcommand, ``-h`` everywhere, readable metavars,
repeatable options marked, command summaries never cut, ``presets``, ``validate
--resolved``, the defaults line of ``run``, and the README's "Using it" command list. Some
checks run real subprocesses (``python -m npmdm_cli.cli``), the rest in-process.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from helpers import assert_no_traceback, cli, tiny_config, write_config  # noqa: I001

from npmdm_cli.cli.conventions import hoist_global_flags
from npmdm_cli.control.presets import PRESETS

REPO = Path(__file__).resolve().parents[2]
#: Every command path of the app (groups by their subcommands).
COMMANDS = [
    "validate",
    "design",
    "presets",
    "run",
    "reproduce",
    "calibrate",
    "crossval",
    "tune",
    "models",
    "report",
    "bench",
    "metrics",
    "export-trace",
    "version",
    "identify friction",
]


def npmdm(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )


def help_of(command: str) -> str:
    result = cli(*command.split(), "-h")
    assert result.exit_code == 0, result.output
    return result.output


# ----- global flags anywhere, -h -----------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["run", "x.yaml", "-q"], ["-q", "run", "x.yaml"]),
        (["-v", "run", "x.yaml", "--debug"], ["-v", "--debug", "run", "x.yaml"]),
        (["metrics", "log.csv", "--label", "-v"], ["metrics", "log.csv", "--label", "-v"]),
        (["run", "x.yaml", "--", "-q"], ["run", "x.yaml", "--", "-q"]),
        (["--debug", "validate", "a.yaml"], ["--debug", "validate", "a.yaml"]),
    ],
)
def test_hoist_global_flags_moves_only_flags_after_the_command(args, expected):
    assert hoist_global_flags(args, {"--label", "--out"}) == expected


def test_debug_after_the_subcommand_shows_the_traceback_in_a_real_process(tmp_path):
    cfg = write_config(tmp_path / "bad.yaml", tiny_config(duration_s=-1.0))
    plain = npmdm("design", str(cfg))
    after = npmdm("design", str(cfg), "--debug")
    before = npmdm("--debug", "design", str(cfg))
    assert plain.returncode == after.returncode == before.returncode == 2
    assert "Traceback" not in plain.stderr
    assert "Traceback" in after.stderr and "Traceback" in before.stderr
    assert plain.stderr.strip().splitlines()[-1] == after.stderr.strip().splitlines()[-1]


@pytest.mark.parametrize(
    "case",
    ["config", "no_results", "usage", "unknown_preset", "unreadable"],
)
def test_debug_shows_the_traceback_of_every_user_error(tmp_path, case):
    """``--debug`` prints the traceback before the one line, for config, usage, results
    and file errors alike; the line and exit code 2 stay as without it."""
    bad = write_config(tmp_path / "bad.yaml", tiny_config(duration_s=-1.0))
    args = {
        "config": ["design", bad],
        "no_results": ["report", tmp_path / "nosuch"],
        "usage": ["run", bad, "--out", ""],
        "unknown_preset": ["presets", "dfmrak"],
        "unreadable": ["design", tmp_path],
    }[case]
    plain, debug = cli(*args), cli(*args, "--debug")
    assert plain.exit_code == debug.exit_code == 2, plain.output + debug.output
    assert "Traceback" not in plain.stderr
    assert "Traceback" in debug.stderr, debug.stderr
    assert plain.stderr.strip().splitlines()[-1] == debug.stderr.strip().splitlines()[-1]


def test_quiet_after_the_subcommand_silences_hints(tmp_path):
    cfg = write_config(tmp_path / "tiny.yaml", tiny_config())
    loud = cli("run", cfg, "--out", tmp_path / "a")
    quiet = cli("run", cfg, "--out", tmp_path / "b", "-q")
    assert loud.exit_code == quiet.exit_code == 0, loud.output + quiet.output
    assert "next: npmdm report" in loud.output
    assert "next:" not in quiet.output and "defaults:" not in quiet.output


def test_quiet_and_verbose_after_the_command_still_exclude_each_other():
    result = cli("version", "-q", "-v")
    assert result.exit_code == 2
    assert "exclude each other" in result.output + result.stderr


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_dash_h_is_help_everywhere(command):
    text = help_of(command)
    assert text.startswith("Usage:")
    assert "-h, --help" in text


def test_dash_h_in_a_real_process():
    proc = npmdm("run", "-h")
    assert proc.returncode == 0 and "Usage:" in proc.stdout and "--jobs N" in proc.stdout


@pytest.mark.parametrize("module", ["npmdm_cli", "npmdm_cli.cli"])
def test_python_dash_m_is_the_npmdm_command(module, tmp_path):
    """``python -m npmdm_cli`` (and ``python -m npmdm_cli.cli``) runs ``npmdm``: its help
    exits 0, a user error prints one line and exits 2."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    run = [sys.executable, "-m", module]
    kw = {"capture_output": True, "text": True, "cwd": tmp_path, "env": env, "timeout": 300}
    proc = subprocess.run([*run, "--help"], **kw)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("Usage:") and "validate" in proc.stdout
    proc = subprocess.run([*run, "validate", "missing.yaml"], **kw)
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, proc.stderr
    assert "missing.yaml" in proc.stderr


# ----- readable help ----------------------------------------------------------------------


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_help_has_readable_metavars(command):
    text = help_of(command)
    for typename in ("<list[", "<str>", "<path>", "<int", "<float", "<bool", "<text>"):
        assert typename not in text, text
    assert "{" not in text.split("\n\n")[0], text  # the usage line: no {config}


@pytest.mark.parametrize("command", COMMANDS)
def test_repeatable_options_say_so(command):
    from typer._click.core import Context
    from typer.main import get_command

    from npmdm_cli.cli import app

    group = get_command(app)

    ctx = Context(group)
    node = group
    for part in command.split():
        node = node.get_command(ctx, part)
    for param in node.params:
        if getattr(param, "multiple", False):
            assert "(repeatable)" in (param.help or ""), (command, param.name)
    if any(getattr(p, "multiple", False) for p in node.params):
        assert "(repeatable)" in help_of(command)


def _summaries(text: str) -> dict[str, str]:
    """The Commands section of a help text: name -> summary with its lines joined."""
    section = text.split("Commands:\n", 1)[1]
    rows: dict[str, str] = {}
    name = None
    for line in section.splitlines():
        match = re.match(r"  (\S+)\s{2,}(.*)", line)
        if match:
            name = match.group(1)
            rows[name] = match.group(2).strip()
        elif name and line.strip():
            rows[name] += " " + line.strip()
    return rows


@pytest.mark.parametrize("group", ["", "identify"])
def test_command_summaries_are_whole_first_paragraphs(group):
    from typer._click.core import Context
    from typer.main import get_command

    from npmdm_cli.cli import app

    root = get_command(app)
    node = root.get_command(Context(root), group) if group else root
    rows = _summaries(help_of(group))
    assert rows, "no Commands section"
    for name, shown in rows.items():
        command = node.get_command(Context(node), name)
        whole = " ".join((command.help or "").split("\n\n")[0].split())
        assert shown == whole, (name, shown)
        assert not shown.endswith("...")
    if group == "identify":
        assert rows["friction"].endswith("constant-velocity log.")


def test_jobs_help_agrees_with_the_readme():
    text = " ".join(help_of("run").split())
    readme = " ".join((REPO / "README.md").read_text().split())
    assert "numba threads" in text and "Python threads" in text
    assert "N numba threads" in readme and "N Python threads" in readme
    assert "processes" not in text.split("--jobs", 1)[1].split("--set")[0]


# ----- README "Using it" agrees with the help ---------------------------------------------


def _readme_commands() -> dict[str, str]:
    """The README's "Using it" block: command -> its line(s), continuation lines joined."""
    text = (REPO / "README.md").read_text()
    block = text.split("## Using it", 1)[1].split("```text\n", 1)[1].split("```", 1)[0]
    listed: dict[str, str] = {}
    command = None
    for line in block.splitlines():
        if line.startswith("npmdm "):
            words = line.split()
            command = "" if words[1].startswith("[") else words[1]
            if command == "identify":
                command = f"identify {words[2]}"
            listed[command] = listed.get(command, "") + " " + line
        elif line.strip() and command is not None:
            listed[command] += " " + line
    return listed


def test_readme_command_list_names_every_command_and_only_real_options():
    listed = _readme_commands()
    assert set(COMMANDS) <= set(listed), sorted(set(COMMANDS) - set(listed))
    assert set(_summaries(help_of(""))) - {"identify"} <= set(listed)
    for command, text in listed.items():
        shown = help_of(command)
        for option in re.findall(r"(?<![\w-])(--[a-z][a-z-]*|-[hqvj])\b", text):
            assert re.search(rf"(?<![\w-]){re.escape(option)}\b", shown), (command, option)


def _synopsis(text: str) -> str:
    return text.split("```text\n", 1)[1].split("```", 1)[0]


def test_docs_usage_synopsis_is_the_readme_s():
    readme = (REPO / "README.md").read_text().split("## Using it", 1)[1]
    assert _synopsis((REPO / "docs" / "usage.md").read_text()) == _synopsis(readme)


def test_readme_metavars_are_the_help_s():
    """``--budget N`` in the README is ``--budget N`` in the help, and ``crossval
    RESULTS...`` its usage line, for every option and argument the synopsis names."""
    for command, text in _readme_commands().items():
        shown = " ".join(help_of(command).split())
        for option, metavar in re.findall(r"(--[a-z][a-z-]*) ([A-Z][A-Z_=]*)\b", text):
            assert f"{option} {metavar}" in shown, (command, option, metavar)
        words = text.split()[1 + len(command.split()) :] if command else []
        usage = shown.split("Usage:", 1)[1].split(" Options", 1)[0]
        for word in words:
            if not re.fullmatch(r"\[?[A-Z][A-Z_]*\]?(\.\.\.)?", word):
                break
            assert word in usage, (command, word, usage)


# ----- presets, validate --resolved, the defaults line ------------------------------------


def test_presets_lists_every_preset_with_law_and_gains():
    result = cli("presets")
    assert result.exit_code == 0, result.output
    for name, (law, _, _, _) in PRESETS.items():
        line = next(x for x in result.output.splitlines() if re.match(rf"\s*{name}\s", x))
        assert law in line
    dfmrac = next(x for x in result.output.splitlines() if re.match(r"\s*dfmrac\s", x))
    assert "10, 10, 1000, 100, 100" in dfmrac and "omega=0.8" in dfmrac
    sigma = next(x for x in result.output.splitlines() if re.match(r"\s*sigma_mrac\s", x))
    assert "sigma=0.0001" in sigma


def test_presets_name_shows_gain_per_feature():
    result = cli("presets", "new_mrac")
    assert result.exit_code == 0, result.output
    rows = dict(re.findall(r"^(x1|x2|one|beta4|beta5)\s+.*\)\s+(\S+)$", result.output, re.M))
    assert rows == {"x1": "10", "x2": "10", "one": "1e6", "beta4": "100", "beta5": "100"}


def test_presets_typo_is_one_line_exit_2_with_a_suggestion():
    proc = npmdm("presets", "dfmrak")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0
    assert "did you mean 'dfmrac'" in proc.stderr and "Traceback" not in proc.stderr


def test_gains_as_a_number_points_at_presets(tmp_path):
    cfg = tiny_config(controllers=[{"preset": "dfmrac", "gains": 2.0}])
    result = cli("validate", write_config(tmp_path / "g.yaml", cfg))
    assert result.exit_code == 2
    assert_no_traceback(result)
    (line,) = result.stderr.strip().splitlines()
    assert "controllers.0.gains" in line and "npmdm presets dfmrac" in line
    assert "5 gains" in line


def test_validate_resolved_fills_every_default_and_round_trips(tmp_path):
    cfg = write_config(
        tmp_path / "min.yaml",
        {
            "duration_s": 0.05,
            "controllers": ["dfmrac", "new_mrac"],
            "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
        },
    )
    result = cli("validate", cfg, "--resolved")
    assert result.exit_code == 0, result.output
    data = yaml.safe_load(result.output)
    assert data["plant"]["parameters"] == "table10"
    assert data["sensor"]["noise_std_m"] == 0.0 and data["dob"]["kind"] == "none"
    assert data["metrics"]["window_s"] == [0.025, None]
    dfmrac, new_mrac = data["controllers"]
    assert dfmrac["gains"] == list(PRESETS["dfmrac"][2])
    assert dfmrac["omega"] == list(PRESETS["dfmrac"][3])
    assert new_mrac["features"] == list(PRESETS["new_mrac"][1]) and "omega" not in new_mrac
    again = cli("validate", write_config(tmp_path / "resolved.yaml", data), "--resolved")
    assert again.exit_code == 0, again.output
    assert yaml.safe_load(again.output) == data


def test_run_names_the_defaults_a_config_relied_on(tmp_path):
    minimal = {
        "duration_s": 0.05,
        "controllers": ["pi_sfc"],
        "reference": {"kind": "sine", "amplitude_m": 1e-6, "frequency_hz": 5.0},
    }
    result = cli("run", write_config(tmp_path / "m.yaml", minimal), "--out", tmp_path / "m")
    assert result.exit_code == 0, result.output
    (line,) = [x for x in result.output.splitlines() if "defaults:" in x]
    for text in ("plant table10", "no sensor noise", "no DOB", "metric window"):
        assert text in line
    assert "--resolved" in line
    full = {
        **minimal,
        "sample_time_s": 1e-4,
        "plant": {"parameters": "table10"},
        "design": {"parameters": "table1"},
        "sensor": {"noise_std_m": 1e-9},
        "dob": {"kind": "none"},
        "metrics": {"window_s": [0.0, None]},
    }
    result = cli("run", write_config(tmp_path / "f.yaml", full), "--out", tmp_path / "f")
    assert result.exit_code == 0, result.output
    assert "defaults:" not in result.output
