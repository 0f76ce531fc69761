"""Benchmarks of the analytic stage (run on demand; figures go into the README).

    python benchmarks/bench_critical.py            # both benchmarks
    python benchmarks/bench_critical.py --grid 50  # smaller landscape

1. One critical state (global minimum over kh, g_f to 1e-10): median over a spread of
   (mu_f/mu_s, r_g) points, after JIT warm-up.
2. The (mu_f/mu_s, r_g) landscape on a GRID x GRID mesh with both cores.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from wrinkle.analytic import critical as C
from wrinkle.analytic.studies import landscape
from wrinkle.bilayer import Bilayer


def bench_point(n_mu=20, rgs=(0.0, 0.5, 1.0, 2.0, 4.0)):
    C.critical_state(Bilayer(10.0, 1.0))  # JIT warm-up / cache load
    ts = []
    for m in np.geomspace(1.5, 1000, n_mu):
        for r in rgs:
            t = time.perf_counter()
            try:
                C.critical_state(Bilayer(m, r))
            except C.CriticalStateError:
                continue
            ts.append(time.perf_counter() - t)
    ts = np.array(ts)
    return {
        "points": int(ts.size),
        "median_ms": 1e3 * float(np.median(ts)),
        "p90_ms": 1e3 * float(np.percentile(ts, 90)),
        "max_ms": 1e3 * float(ts.max()),
    }


def bench_landscape(grid=200, workers=2):
    landscape([10.0], [1.0], workers=1)  # warm-up
    t = time.perf_counter()
    ds = landscape(np.geomspace(1.01, 100, grid), np.linspace(0, 10, grid), workers=workers)
    wall = time.perf_counter() - t
    return {
        "grid": f"{grid}x{grid}",
        "workers": workers,
        "wall_s": wall,
        "failed_points": int(np.isnan(ds.g_f_cr.values).sum()),
    }


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    ap = argparse.ArgumentParser()
    ap.add_argument("--grid", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    out = {
        "machine": f"{platform.machine()}, {platform.python_version()}",
        "critical_state": bench_point(),
        "landscape": bench_landscape(a.grid, a.workers),
    }
    emit(
        "bench_critical",
        out,
        [
            ("one critical state, median", out["critical_state"]["median_ms"], "ms", ("<=", 5)),
            (
                f"{out['landscape']['grid']} landscape, {a.workers} processes",
                out["landscape"]["wall_s"],
                "s",
                ("<=", 120),
            ),
        ],
        store,
    )
