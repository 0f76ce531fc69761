"""Benchmark of the sparse symmetric factorisations with inertia (run on demand; figures go
into the README): MKL PARDISO's L D L^T against SuperLU's L U in symmetric mode.

    python benchmarks/bench_solvers.py            # levels 2, 3, 4 (about 1 min)

Model: mu_f/mu_s = 10, r_g = 1, L = 4 L_crw, depth 30 L_crw (a phase-diagram point), flat
state at g_f = 0.2 (indefinite: 14 negative eigenvalues at level 3). Reported per level:
numerical factorisation and solve times (median of 5, PARDISO's analysis done before), both
inertias (they must agree) and the relative difference of the solutions.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.fe import pardiso
from wrinkle.fe.linalg import superlu
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem


def _median_time(f, n=5):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), out


def main(levels=(2, 3, 4), g=0.2):
    loc, Lcrw = sinusoidal_minimum(Bilayer(10.0, 1.0, 0.49), "L_crw")
    rows = []
    for level in levels:
        model = BilayerModel(Bilayer(10.0, 1.0, 0.49), 4 * Lcrw, 30 * Lcrw, Lcrw, level)
        prob = BilayerProblem(model)
        J = prob.jacobian(prob.to_x(model.flat_state(g)), g)
        b = np.random.default_rng(0).standard_normal(J.shape[0])
        t_lu, lu = _median_time(lambda J=J: superlu(J))
        t_lu_solve, x_lu = _median_time(lambda lu=lu, b=b: lu.solve(b))
        row = {
            "level": level,
            "dofs": J.shape[0],
            "superlu_factorise_s": t_lu,
            "superlu_solve_s": t_lu_solve,
            "superlu_negative": lu.negative,
        }
        if pardiso.available():
            pardiso.factorise(J)  # analysis of this structure (once per handle)
            t_pd, pd = _median_time(lambda J=J: pardiso.factorise(J))
            t_pd_solve, x_pd = _median_time(lambda pd=pd, b=b: pd.solve(b))
            row.update(
                pardiso_factorise_s=t_pd,
                pardiso_solve_s=t_pd_solve,
                pardiso_negative=pd.negative,
                speedup=t_lu / t_pd,
                solution_rel_diff=float(np.linalg.norm(x_pd - x_lu) / np.linalg.norm(x_lu)),
            )
        rows.append(row)
        print(json.dumps(row))
    return rows


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, nargs="+", default=[2, 3, 4])
    main(tuple(ap.parse_args().levels))
