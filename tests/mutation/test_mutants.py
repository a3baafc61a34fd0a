"""The mutation check's own rules: unique names, at least 20 mutants, loud missing snippets."""

from __future__ import annotations

from tests.mutation.mutants import MUTANTS, Mutant
from tests.mutation.run import check_snippets, first_failure, main


def test_names_are_unique_and_there_are_at_least_20():
    names = [m.name for m in MUTANTS]
    assert len(names) == len(set(names))
    assert len([m for m in MUTANTS if not m.full]) >= 20


def test_every_mutant_changes_its_snippet_and_names_tests():
    for m in MUTANTS:
        assert m.old != m.new, m.name
        assert m.tests and all(t.startswith("tests/") for t in m.tests), m.name


def test_a_missing_snippet_names_the_mutant():
    ghost = Mutant("GHOST", "nothing", "engine/loop.py", "no such line in the loop", "x", ("t",))
    twice = Mutant("TWICE", "ambiguous", "engine/loop.py", "\n", "x", ("t",))
    gone = Mutant("GONE", "moved file", "engine/no_such_file.py", "a", "b", ("t",))
    problems = check_snippets([ghost, twice, gone])
    assert len(problems) == 3
    assert problems[0].startswith("mutant GHOST: snippet found 0 times in npmdm_cli/engine/loop.py")
    assert problems[1].startswith("mutant TWICE: snippet found")
    assert problems[2] == "mutant GONE: npmdm_cli/engine/no_such_file.py does not exist"


def test_unknown_mutant_name_is_exit_2(capsys):
    assert main(["--only", "NO_SUCH_MUTANT"]) == 2
    assert "NO_SUCH_MUTANT" in capsys.readouterr().err


def test_first_failure_reads_pytest_summary():
    out = "....\nFAILED tests/unit/a.py::test_b[x] - AssertionError: 1\n1 failed"
    assert first_failure(out) == "tests/unit/a.py::test_b[x]"
    assert first_failure("3 passed") == ""
