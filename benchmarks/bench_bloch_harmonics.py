"""Harmonic refinement of one Bloch stability boundary away from B2 (run on demand; figures
go into the README).

    OMP_NUM_THREADS=1 python benchmarks/bench_bloch_harmonics.py [mu_ratio q_over_k N...]

The map's resolution (``MAP_REFERENCE``, N = 10) is converged for B2; the boundary of a Bloch
number whose crossing lies far above B2 sits on a more strongly nonlinear wrinkle. This
refines the harmonics alone (degree and depth of the B2 reference, the B2 cell's depth; the
depth is checked by one deep cell at N = 12) and prints each member's crossing, run time,
the contraction of the differences and the Aitken value of the last three members.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import replace

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.bloch.cell import Cell
from wrinkle.bloch.convergence import REFERENCE, map_resolution
from wrinkle.bloch.wrinkle import WrinkleBranch, bloch_crossing, bloch_test


def crossing(mu, q_over_k, N, depth_q, nu=0.49, rg=1.0):
    loc, _ = sinusoidal_minimum(Bilayer(mu, rg, nu))
    q_min = depth_q * loc.kh
    res = map_resolution(replace(REFERENCE, harmonics=N), loc.kh, q_min)
    t = time.perf_counter()
    br = WrinkleBranch(Cell(Bilayer(mu, rg, nu), loc.kh, res, q_min), loc.g_f)
    test = bloch_test(br.problem, q_over_k * loc.kh)
    while test(br.points[-1].u, br.points[-1].g_f) > 0 and br.points[-1].g_f < 4 * loc.g_f:
        br.extend(2)  # until the block is indefinite at the branch's end
    c = bloch_crossing(br, q_over_k * loc.kh)
    g = None if c is None else c.g_f
    return {"N": N, "q_min_over_k": depth_q, "g_f": g, "runtime_s": time.perf_counter() - t}


def main(mu=10.0, q_over_k=0.25, harmonics=(8, 10, 12, 14, 16)):
    rows = [crossing(mu, q_over_k, N, 0.5) for N in harmonics]
    g = [r["g_f"] for r in rows]
    d = [b - a for a, b in zip(g[:-1], g[1:], strict=True)]
    out = {
        "mu_ratio": mu,
        "q_over_k": q_over_k,
        "members": rows,
        "contraction": [b / a for a, b in zip(d[:-1], d[1:], strict=True)],
        "aitken": g[-1] - d[-1] ** 2 / (d[-1] - d[-2]),
        "deep_cell_N12": crossing(mu, q_over_k, 12, 1.0 / 32),
    }
    return out


if __name__ == "__main__":
    a = sys.argv[1:]
    kw = {}
    if a:
        kw["mu"] = float(a[0])
    if len(a) > 1:
        kw["q_over_k"] = float(a[1])
    if len(a) > 2:
        kw["harmonics"] = tuple(int(x) for x in a[2:])
    print(json.dumps(main(**kw), indent=1))
