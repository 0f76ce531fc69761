"""Stored benchmark figures: a benchmark run with ``--store`` also writes
``benchmarks/results/<name>.json`` (its measures against their targets, the machine, the
commit, the full result), which ``wrinkle docs`` renders into ``docs/performance.md``; the
figures in the docs are never typed.

A measure is ``(what, value, unit, target)``, ``target`` ``(op, bound)`` with ``op`` one of
``<=``, ``>=`` (or ``None``: reported, no target).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from wrinkle.io import git_commit, write_text
from wrinkle.runrecord import cpu_model

RESULTS = Path(__file__).resolve().parent / "results"
_THREADS = ("NUMBA_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS")


def store_requested() -> bool:
    """Whether ``--store`` is on the command line (removed from ``sys.argv``, so the script's
    own parser does not see it)."""
    if "--store" in sys.argv:
        sys.argv.remove("--store")
        return True
    return False


def _met(value, target):
    if target is None or value is None:
        return None
    op, bound = target
    return bool(value <= bound) if op == "<=" else bool(value >= bound)


def emit(name: str, result: dict, measures, store: bool) -> None:
    """Print ``result`` as JSON; with ``store``, also write the stored figures of ``name``."""
    print(json.dumps(result, indent=1))
    if not store:
        return
    rec = {
        "benchmark": name,
        "command": " ".join(["python", f"benchmarks/{name}.py", *sys.argv[1:]]),
        "cpu_model": cpu_model(),
        "cores": os.cpu_count(),
        "threads": {k: os.environ.get(k, "default") for k in _THREADS},
        "git_commit": git_commit(),
        "measures": [
            {
                "what": what,
                "value": value,
                "unit": unit,
                "target": None if target is None else f"{target[0]} {target[1]:g}",
                "met": _met(value, target),
            }
            for what, value, unit, target in measures
        ],
        "result": result,
    }
    write_text(json.dumps(rec, indent=1) + "\n", RESULTS / f"{name}.json")
