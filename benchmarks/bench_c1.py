"""Benchmarks of the weakly nonlinear stage (run on demand; figures go into the README).

    python benchmarks/bench_c1.py

1. One c1 point at the default resolution (6 significant digits): median over 12 points.
2. The Fig 6 boundary: c1 = 0 and Biot threshold for 40 stiffness ratios, 2 processes.
"""

from __future__ import annotations

import time

import numpy as np

from wrinkle.analytic import weakly_nonlinear as W
from wrinkle.analytic.studies import c1_boundary_curve
from wrinkle.bilayer import Bilayer


def bench_point():
    W.c1_coefficient(Bilayer(10.0, 1.0))  # JIT warm-up
    ts = []
    for m in (1.5, 2.5, 10.0, 50.0):
        for r in (0.0, 0.5, 1.0):
            t = time.perf_counter()
            W.c1_coefficient(Bilayer(m, r))
            ts.append(time.perf_counter() - t)
    return {
        "points": len(ts),
        "median_ms": 1e3 * float(np.median(ts)),
        "max_ms": 1e3 * float(np.max(ts)),
    }


def bench_boundary(n=40, workers=2):
    t = time.perf_counter()
    ds = c1_boundary_curve(np.geomspace(1.5, 50, n), workers=workers, with_transition=False)
    return {
        "ratios": n,
        "workers": workers,
        "wall_s": time.perf_counter() - t,
        "missing": int(np.isnan(ds.growth_ratio_c1.values).sum()),
    }


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    out = {"c1_point": bench_point(), "fig6_boundary": bench_boundary()}
    emit(
        "bench_c1",
        out,
        [
            (
                "one c1 at 6-digit convergence, median",
                out["c1_point"]["median_ms"],
                "ms",
                ("<=", 100),
            ),
            (
                "Fig 6 boundary, 40 stiffness ratios",
                out["fig6_boundary"]["wall_s"],
                "s",
                ("<=", 60),
            ),
        ],
        store,
    )
