"""Shared by the chaos cases of hostile storage and hostile inputs
(``test_storage_integrity.py``, ``test_hostile_inputs.py``): the command checked for time,
memory and exit 3 (:func:`npmdm`), its one error line (:func:`one_line`), and the small
sweep config they run (:data:`CONFIG`).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import chaos_helpers  # tests/chaos/chaos_helpers.py

#: Wall-time bound of one command [s]; generous for a loaded 2-core CI machine.
TIME_S = 120

CONFIG = """name: chaos
duration_s: 0.05
controllers: [pi_sfc, new_mrac]
reference: {kind: sine, amplitude_m: 1.0e-7, frequency_hz: 1.0}
sweep:
  product: {reference.amplitude_m: [5.0e-8, 1.0e-7]}
"""


def npmdm(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``npmdm ARGS``; assert it ends in time, in memory, and not with 3."""
    o = chaos_helpers.npmdm(*args, cwd=cwd or Path.cwd(), timeout=TIME_S)
    assert o.code != 3, o.stderr
    assert o.wall_s < TIME_S
    assert o.maxrss_kib * 1024 < chaos_helpers.MEMORY_BOUND, f"{o.maxrss_kib / 1024:.0f} MiB"
    return subprocess.CompletedProcess(list(args), o.code, o.stdout, o.stderr)


PROGRESS = re.compile(r"^[\w.-]+: (evaluation \d|\d+/\d+ runs|defaults:)")


def one_line(err: str) -> str:
    """The one error line of a refusal (warnings and progress lines aside)."""
    lines = [x for x in err.splitlines() if x and "warning:" not in x and not PROGRESS.match(x)]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]
