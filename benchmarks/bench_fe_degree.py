"""B1 of the FE model against the exact finite-model reference, by element degree and mesh
(run on demand; figures go into the README).

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python benchmarks/bench_fe_degree.py [mu_ratio]

One wavelength of the local minimum (width L_crw, depth 30 L_crw, sliding ends) at
``mu_f/mu_s`` (default 10), ``r_g = 1``. For every degree p = 2..6 the mesh levels 0..4 and
two finer ones (L5: 16 elements per wavelength, 3 film rows; L6: 22, 4) are tried from the
coarsest until the relative error of B1 is <= 1e-6; each row: dofs, error, run time (model
and flat-path bifurcation, after a warm-up of the kernels). The issue's target: p = 5 reaches
1e-6 in <= 1/3 the run time of p = 3.
"""

from __future__ import annotations

import math
import sys
import time

from wrinkle.analytic.critical import local_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.fe.eigen import EigenError, flat_bifurcations
from wrinkle.fe.element import DEGREES
from wrinkle.fe.mesh import LEVELS, MeshLevel
from wrinkle.fe.model import BilayerModel

FINER = {
    "L5": MeshLevel(per_wave=16, n_film=3, h0_per_wave=0.035, grading=1.13),
    "L6": MeshLevel(per_wave=22, n_film=4, h0_per_wave=0.025, grading=1.1),
}
TARGET = 1e-6


def b1(mu, L, p, level, nu=0.49):
    """One member; a mesh too coarse to hold the mode is a row without an error."""
    t = time.perf_counter()
    m = BilayerModel(Bilayer(mu, 1.0, nu), L, 30 * L, L, level, degree=p)
    try:
        (pt,) = flat_bifurcations(m, 1)
    except EigenError as exc:
        return {"dofs": m.ndof, "error": None, "failed": str(exc)[:80]}
    return {"dofs": m.ndof, "error": pt.g_f / pt.g_ref - 1, "runtime_s": time.perf_counter() - t}


def main(mu=10.0):
    loc = local_minimum(Bilayer(mu, 1.0, 0.49))
    L = 2 * math.pi / loc.kh
    b1(mu, L, 3, 0)  # JIT warm-up
    levels = {str(k): v for k, v in LEVELS.items()} | FINER
    out = {"mu_ratio": mu, "width_over_hf": L, "degrees": {}}
    for p in DEGREES:
        rows = []
        for name, lv in levels.items():
            r = b1(mu, L, p, lv) | {"level": name}
            rows.append(r)
            if r["error"] is not None and abs(r["error"]) <= TARGET:
                break
        out["degrees"][p] = rows
    reach = {
        p: rows[-1]
        for p, rows in out["degrees"].items()
        if rows[-1]["error"] is not None and abs(rows[-1]["error"]) <= TARGET
    }
    out["time_to_1e-6"] = {p: r["runtime_s"] for p, r in reach.items()}
    if 3 in reach and 5 in reach:
        out["p5_over_p3"] = reach[5]["runtime_s"] / reach[3]["runtime_s"]
    return out


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    out = main(*(float(a) for a in sys.argv[1:2]))
    emit(
        "bench_fe_degree",
        out,
        [("B1 to 1e-6: run time of p = 5 over p = 3", out.get("p5_over_p3"), "", ("<=", 1 / 3))],
        store,
    )
