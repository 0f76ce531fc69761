"""Benchmarks of the Bloch-Floquet reference (run on demand; figures go into the README).

    OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 python benchmarks/bench_bloch.py [mu_ratio growth_ratio]

1. B2 alone at the reference resolution (converged to < 1e-4 by the refinement study of
   ``wrinkle bloch``): the wrinkled branch from the flat cell to the lower class's crossing.
2. Both classes' crossings (B2 and the other copy's period doubling).
3. The stability map of one point: the branch from B1 to 1.5 x g_f(B2), 32 Bloch numbers, at
   the map's resolution (converged: within 1e-4 of the extrapolated B2) and, for comparison,
   at the B2 reference's; each with its q = k/2 boundary against B2.
"""

from __future__ import annotations

import sys
import time

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.bloch.cell import Cell, Resolution
from wrinkle.bloch.convergence import MAP_REFERENCE, REFERENCE, bloch_map
from wrinkle.bloch.wrinkle import period_doubling, q_grid


def main(mu=10.0, rg=1.0, nu=0.49):
    loc, _ = sinusoidal_minimum(Bilayer(mu, rg, nu))
    warm = Cell(Bilayer(mu, rg, nu), loc.kh, Resolution(harmonics=2, degree=2), 0.5 * loc.kh)
    period_doubling(warm, loc.g_f)  # JIT warm-up
    out = {"mu_ratio": mu, "growth_ratio": rg}
    cell = Cell(Bilayer(mu, rg, nu), loc.kh, REFERENCE, q_min=0.5 * loc.kh)
    both = period_doubling(cell, loc.g_f)
    t = time.perf_counter()
    alone = period_doubling(
        Cell(Bilayer(mu, rg, nu), loc.kh, REFERENCE, 0.5 * loc.kh), loc.g_f, centres=(both.centre,)
    )
    out["b2_alone_s"] = time.perf_counter() - t
    out["b2"] = alone.g_f
    out["both_classes_s"] = both.runtime_s
    out["classes"] = {c: x.g_f for c, x in both.classes.items()}
    for name, res in (("map", MAP_REFERENCE), ("map_at_reference", REFERENCE)):
        t = time.perf_counter()
        m = bloch_map(Bilayer(mu, rg, nu), loc.kh, loc.g_f, q_grid(32), 1.5 * alone.g_f, res)
        out[f"{name}_32q_s"] = time.perf_counter() - t
        out[f"{name}_resolution"] = m.branch.cell.res.to_dict()
        out[f"{name}_points"] = len(m.g_f)
        out[f"{name}_b2_relative_error"] = float(m.boundary_g_f[-1] / alone.g_f - 1)
    return out


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    args = [float(a) for a in sys.argv[1:3]]
    out = main(*args)
    emit(
        "bench_bloch",
        out,
        [
            ("B2 alone at the reference resolution", out["b2_alone_s"], "s", ("<=", 20)),
            ("Bloch map, 32 Bloch numbers, map resolution", out["map_32q_s"], "s", ("<=", 60)),
        ],
        store,
    )
