"""Hostile configs through the real CLI: ``npmdm validate`` exits 2 with one line, quickly.

Each case runs ``npmdm validate`` in a subprocess. The wall-clock bound is twice the time
of a valid config's ``validate`` on the same machine plus 10 s: the interpreter's start-up
(5-15 s on the loaded shared 2-core machine, varying from call to call) is not what is
tested, the refusal is; the strict 2 s bound on the refusal itself is in
tests/unit/config/test_hostile.py. Before the limits, the billion-laughs document took
minutes.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "configs" / "table02_sine_sim.yaml"
# 9 levels of 9 aliases: 342 bytes that stand for 387 million strings
BILLION_LAUGHS = "\n".join(
    ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    + [
        f"{c}: &{c} [{','.join(['*' + p] * 9)}]"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    ]
    + ["duration_s: *i"]
)
VALID = """\
name: t
duration_s: 1.0
controllers: [pi_sfc, new_mrac]
reference: {kind: sine, amplitude_m: 1.0e-6, frequency_hz: 1.0}
"""


def npmdm(*args: str) -> tuple[subprocess.CompletedProcess, float]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "npmdm_cli.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    return done, time.perf_counter() - start


@pytest.fixture(scope="module")
def baseline_s(tmp_path_factory) -> float:
    path = tmp_path_factory.mktemp("ok") / "ok.yaml"
    path.write_text(VALID)
    done, elapsed = npmdm("validate", str(path))
    assert done.returncode == 0, done.stderr
    return elapsed


CASES = {
    "billion_laughs": (BILLION_LAUGHS, [], "expands to more than 100,000 nodes"),
    "depth": ("a: " + "[" * 1000 + "]" * 1000 + "\n", [], "nested deeper than 32 levels"),
    "nul_in_comment": (VALID + "# \x00\n", [], "control character U+0000"),
    "esc_in_set": (VALID, ["name=a\x1bb"], "control character U+001B"),
    "set_index": (VALID, ["controllers.99.gains=[1]"], "index 99 is out of range"),
    "set_blame": (VALID, ["design.r_lqr=0"], "c.yaml: --set design.r_lqr=0: design.r_lqr:"),
    "amplitude_1": (VALID, ["reference.amplitude_m=1"], "beyond plant.position_bound_m"),
    "nyquist": (VALID, ["reference.frequency_hz=8000"], "at or above the Nyquist"),
    "memory": (VALID, ["duration_s=1e9"], "a run holds at most 1e+09"),
    "long_name": (VALID, ["name=" + "n" * 300], "a file name holds at most 255"),
    "duplicate_sweep": (
        VALID + "sweep: {product: {reference.amplitude_m: [1.0e-7, 1.0e-7]}}\n",
        [],
        "is given twice",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_hostile_config_is_one_line_exit_2(tmp_path, baseline_s, case):
    text, sets, fragment = CASES[case]
    path = tmp_path / "c.yaml"
    path.write_text(text, encoding="utf-8")
    args = ["validate", str(path)]
    for item in sets:
        args += ["--set", item]
    done, elapsed = npmdm(*args)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], done.stderr
    assert "Traceback" not in done.stderr
    assert elapsed < 2 * baseline_s + 10.0


def test_readme_override_example_on_a_shipped_config():
    done, _ = npmdm("validate", str(SHIPPED), "--set", "controllers.1.gains=[1,1,1,1,1]")
    assert done.returncode == 0, done.stderr


ESCAPES_AND_NAMES = {
    "escape_esc": ("c.yaml", VALID + 'description: "\\e[31mred"\n', [], "U+001B in a string"),
    "escape_cr": ("c.yaml", VALID + 'table: "a\\rb"\n', [], "U+000D in a string"),
    "escape_nul": ("c.yaml", VALID + 'description: "a\\0b"\n', [], "U+0000 in a string"),
    "escape_in_set": ("c.yaml", VALID, ['description="\\e[2J"'], "U+001B in a string"),
    "dots_stem": ("....yaml", VALID.replace("name: t\n", ""), [], "the file stem '...'"),
    "set_name": ("c.yaml", VALID, ["name=../up"], "'../up' is not a name"),
    "controller_name": ("c.yaml", VALID, ["controllers.0.name=a/b"], "'a/b' is not a name"),
}


@pytest.mark.parametrize("case", sorted(ESCAPES_AND_NAMES))
def test_escapes_and_names_are_one_line_exit_2(tmp_path, case):
    file_name, text, sets, fragment = ESCAPES_AND_NAMES[case]
    path = tmp_path / file_name
    path.write_text(text, encoding="utf-8")
    args = ["run", str(path), "--dry-run"]
    for item in sets:
        args += ["--set", item]
    done, _ = npmdm(*args)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], done.stderr
    assert "\x1b" not in done.stderr and "\r" not in done.stderr
