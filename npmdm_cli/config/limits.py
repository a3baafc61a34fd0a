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
#: Runs of more samples than this (419 s at 10 kHz) without a scenario are streamed: signals,
#: kernel and metrics :data:`CHUNK_SAMPLES` at a time (``study.simulation``), in memory that
#: does not grow with the duration. Every shipped run is shorter.
STREAM_ABOVE_SAMPLES = 1 << 22
#: Samples per chunk of a streamed run (105 s at 10 kHz).
CHUNK_SAMPLES = 1 << 20
#: Float64 arrays of one sample each that a whole-record run holds at its peak: r, r_dot,
#: r_ddot, noise and the sine's sin and cos (memoised), e, the metrics' three work arrays
#: and the Welch spectra; measured (``benchmarks/long_run.py``), not counted by hand.
ARRAYS_PER_SAMPLE = 12
#: The same for a streamed run's chunk: its signals, the reference's temporaries, e and the
#: streamed metrics' work arrays and spectra (``benchmarks/long_run.py``).
ARRAYS_PER_CHUNK_SAMPLE = 18
#: Most samples in one run (27.8 h at 10 kHz). A streamed run's length is bounded by its
#: time, not its memory: at the warm kernel's ~1e6 samples per second this is ~15-30 min.
MAX_RUN_SAMPLES = 10**9
#: Trace columns kept per saved sample beside the 2 x n_features weight and feature
#: columns; at least ``engine.loop.N_TRACE`` (a test holds them together).
TRACE_COLUMNS = 18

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


def run_memory_bytes(duration_s: float, sample_time_s: float, streamed: bool = True) -> float:
    """Memory one run needs without traces, beyond the loaded interpreter and kernel.

    ``8 * ARRAYS_PER_SAMPLE * n`` bytes for ``n = duration_s / sample_time_s`` samples
    held whole (300 s at 10 kHz: 275 MiB), ``8 * ARRAYS_PER_CHUNK_SAMPLE * CHUNK_SAMPLES``
    (144 MiB) for a streamed run (``n > STREAM_ABOVE_SAMPLES`` and ``streamed``: no
    scenario). Within 1.5x of the measured peak (``benchmarks/long_run.py``).
    """
    n = duration_s / sample_time_s
    if n > STREAM_ABOVE_SAMPLES and streamed:
        return 8.0 * ARRAYS_PER_CHUNK_SAMPLE * CHUNK_SAMPLES
    return 8.0 * ARRAYS_PER_SAMPLE * n


def trace_memory_bytes(
    duration_s: float, sample_time_s: float, n_features: int, trace_every: int
) -> float:
    """Memory of a run's kept traces: ``8 * ceil(n / every) * (TRACE_COLUMNS + 2 n_features)``."""
    n = duration_s / sample_time_s
    kept = -(-n // trace_every)
    return 8.0 * kept * (TRACE_COLUMNS + 2 * n_features)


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
