"""parallel.batch_speedup in this fresh process. Argument: REPEAT. Prints one JSON line."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # benchmarks/

import json
import sys

from parallel import batch_speedup

print(json.dumps(batch_speedup(repeat=int(sys.argv[1]))))
