"""The stated limits a config must respect (listed in ``docs/usage.md``, "What validate refuses").

Each turns hostile or mistaken input into a one-line config error (exit 2) within a second.
The shipped configs are far inside them (at most 2.6 KiB, 4 levels deep, no aliases).
"""

from __future__ import annotations

import re

#: Largest config file read, in bytes (checked before parsing): 25 times the largest
#: shipped config, and small enough for ruamel.yaml's pure-Python scanner to finish in about
#: half a second on an idle machine.
MAX_DOCUMENT_BYTES = 64 * 1024
#: Deepest nesting of mappings and lists (the root mapping is depth 1).
MAX_DEPTH = 32
#: Most ``*alias`` references in one document.
MAX_ALIASES = 100
#: Most nodes in the document with every alias expanded ("billion laughs" guard).
MAX_EXPANDED_NODES = 100_000
#: Most digits in an integer scalar (Python refuses ``int()`` beyond 4300).
MAX_INT_DIGITS = 100
#: Longest ``--set`` argument, in characters.
MAX_SET_CHARS = 64 * 1024
#: Longest name that becomes a file or folder name: NAME_MAX of Linux, macOS and Windows.
NAME_MAX_BYTES = 255
#: Characters shown of a value inside an error message.
REPR_LIMIT = 60

#: Most runs in one config's matrix (sweep cells times controllers). ``validate`` expands
#: and checks every scenario (~1.4 ms of CPU each, one controller per scenario the worst
#: case): 5000 runs take 7.1 s of CPU and 91 MB, inside 10 s and 1 GB; the largest
#: shipped config has 768 runs.
MAX_SWEEP_RUNS = 5_000
#: Memory one run may need (its signals and traces); a config past it is refused.
RUN_MEMORY_BUDGET_BYTES = 2 * 1024**3
#: Most samples in one run (27.8 h at 10 kHz). A streamed run's length is bounded by its
#: time, not its memory: at the warm kernel's ~1e6 samples per second this is ~15-30 min.
MAX_RUN_SAMPLES = 10**9
#: C0 control characters except TAB, LF and CR, and DEL: rejected anywhere, comments too.
CONTROL_CHARACTERS = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")


def control_character(text: str) -> tuple[int, int, str] | None:
    """``(line, column, "U+0007")`` (1-based) of the first :data:`CONTROL_CHARACTERS`, or None."""
    match = CONTROL_CHARACTERS.search(text)
    if match is None:
        return None
    start = match.start()
    line = text.count("\n", 0, start) + 1
    column = start - (text.rfind("\n", 0, start) + 1) + 1
    return line, column, f"U+{ord(match.group()):04X}"


#: A name that becomes a file or folder name (the experiment's results folder, a controller's
#: label): no path separator, no leading dot, nothing a shell or a CSV reads specially.
NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


def name_problem(name: str) -> str | None:
    """Why ``name`` cannot be a file name (too long, or not :data:`NAME_RE`), or ``None``."""
    size = len(name.encode("utf-8", "surrogatepass"))
    if size > NAME_MAX_BYTES:
        return f"is {size} bytes long; a file name holds at most {NAME_MAX_BYTES}"
    if NAME_RE.fullmatch(name) is None:
        shown = repr(name if len(name) <= REPR_LIMIT else name[: REPR_LIMIT - 3] + "...")
        return (
            f"{shown} is not a name: letters, digits, _ . - only, starting with a letter or digit"
        )
    return None
