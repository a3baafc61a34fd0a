"""The command line's words in the Python API's terms (:mod:`npmdm_cli.api`).

A problem the CLI reports about ``--set KEY`` or ``--model X`` reaches an API caller as one
about ``overrides["KEY"]`` or ``model=X`` (:func:`api_wording`); ``jobs=`` is checked as
``--jobs`` is (:func:`jobs_problem`). The CLI's own messages are not changed.
"""

from __future__ import annotations

import re

#: The CLI options an API message may name, as the API's arguments: ``--model X: ...`` is
#: ``model=X: ...`` from :func:`run` (``--set KEY`` is ``overrides[KEY]``).
API_NAMES = {
    "--model": "model=",
    "--out": "out=",
    "--controller-overlay": "controller_overlay=",
    "--jobs": "jobs=",
    "--results": "results=",
    "--configs": "configs=",
    "--only": "tables",
    "--budget": "budget=",
    "--scheduler": "scheduler=",
}
#: The options each API function takes (as keyword arguments): only these are reworded in
#: its messages (``tune``'s ``--model X`` names a model of the tuning config, not an argument).
FUNCTION_OPTIONS = {
    "run": ("--set", "--model", "--out", "--controller-overlay", "--jobs"),
    "reproduce": ("--model", "--results", "--configs", "--only", "--controller-overlay", "--jobs"),
    "tune": ("--results", "--budget", "--scheduler", "--jobs"),
}

#: Why ``--jobs 0`` is refused, as the CLI says it (``typer.Option(min=1)``).
JOBS_MINIMUM = "Input should be greater than or equal to 1"

_CLI_LABEL = re.compile(
    r"(^|: )(?:--set (?P<key>[^=:\s]+)|(?P<option>" + "|".join(map(re.escape, API_NAMES)) + r"))"
    r"(?P<after>[ =:]|$)"
)


def api_wording(line: str, function: str | None = None) -> str:
    """A CLI problem line as the API words it: its ``--set KEY`` is ``overrides["KEY"]``, its
    ``--model X`` ``model=X`` (:data:`API_NAMES`); the rest, hints included, is unchanged.

    Only a label that opens the line or follows ``": "`` is translated: a hint such as
    ```npmdm run CONFIG --model``` keeps the CLI's syntax. With ``function`` (a
    :data:`FUNCTION_OPTIONS` key) only the options that function takes are.
    """
    takes = FUNCTION_OPTIONS.get(function) if function is not None else None

    def reworded(match: re.Match) -> str:
        head, after = match.group(1), match.group("after")
        option = "--set" if match.group("key") is not None else match.group("option")
        if takes is not None and option not in takes:
            return match.group(0)
        if match.group("key") is not None:
            return f'{head}overrides["{match.group("key")}"]{after}'
        name = API_NAMES[match.group("option")]
        if name.endswith("="):
            return head + (name if after == " " else name[:-1] + after)
        return head + name + after

    return _CLI_LABEL.sub(reworded, line)


def jobs_problem(jobs: object) -> str | None:
    """Why the API refuses ``jobs=``, as the CLI refuses ``--jobs`` (an integer >= 1,
    ``typer.Option(min=1)``), in its words; None if it is fine."""
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        return f"npmdm: jobs={jobs!r}: Input should be a valid integer"
    if jobs < 1:
        return f"npmdm: jobs={jobs}: {JOBS_MINIMUM}"
    return None
