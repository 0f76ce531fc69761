"""Benchmarks of the FE stage (run on demand; figures go into the README).

    python benchmarks/bench_fe.py            # ours only
    pip install -e ".[peer]" && python benchmarks/bench_fe.py --peer   # + scikit-fem

1. First five flat-path bifurcation points of each Table-2 model at the default mesh
   (accuracy vs the exact finite-model reference, wall time, peak memory of the process).
2. Tangent assembly throughput on the Table-2 (r_g = 2.065) mesh: ours (numba kernel +
   CSR scatter, also computing energy and residual) against scikit-fem (ElementQuadP(3), the
   same 16-node bicubic element, 4x4 Gauss points, the same grown log-J neo-Hookean moduli
   written as a vectorised form) on the same mesh.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from wrinkle.bilayer import Bilayer
from wrinkle.fe.eigen import fe_eigen
from wrinkle.fe.model import BilayerModel

TABLE2 = [(2.065, 67.4701), (2.15, 81.4774), (2.2, 104.1449)]


def bench_table2():
    fe_eigen(Bilayer(10.0, 1.0), 11.4, 30.0, modes=1, level=0)  # JIT warm-up (level 0 resolves one)
    out = []
    for rg, L in TABLE2:
        r = fe_eigen(Bilayer(2.5, rg), L, 7.5 * L)
        err = max(m["g_f"] / m["g_ref"] - 1 for m in r["modes"])
        out.append(
            {
                "growth_ratio": rg,
                "dofs": r["dofs"],
                "wall_s": r["runtime_s"],
                "max_rel_err": err,
                "waves": [m["waves"] for m in r["modes"]],
            }
        )
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {"models": out, "peak_rss_MB": peak}


def _model():
    rg, L = TABLE2[0]
    return BilayerModel(Bilayer(2.5, rg), L, 7.5 * L, L / 4)


def bench_ours(model, g=0.4, repeat=5):
    u = model.flat_state(g)
    model.evaluate(u, g)
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        model.evaluate(u, g)
        ts.append(time.perf_counter() - t)
    n = len(model.mesh.conn)
    return {"elements": n, "dofs": model.ndof, "best_s": min(ts), "elements_per_s": n / min(ts)}


def bench_skfem(model, g=0.4, repeat=5):
    import skfem
    from skfem.helpers import grad

    m = model.mesh
    xe = np.unique(np.concatenate([m.origin[:, 0], m.origin[:, 0] + m.hx]))
    ye = np.unique(np.concatenate([m.origin[:, 1], m.origin[:, 1] + m.hy]))
    mesh = skfem.MeshQuad.init_tensor(xe, ye)
    basis = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementQuadP(3)), intorder=7)
    mid_y = mesh.p[1, mesh.t].mean(axis=0)
    film = mid_y > 0
    mu_e = np.where(film, 1.0, model.r_m)
    lam_e = np.where(film, model.lam_el[m.film][0], model.lam_el[~m.film][0])
    g_e = np.where(film, g, model.growth_ratio * g)
    u0 = basis.project(lambda x: np.array([0 * x[0], 0.1 * x[1]]))  # a non-trivial state

    @skfem.BilinearForm
    def tangent(u, v, w):
        s = 1.0 + w["g"]
        F = np.eye(2)[:, :, None, None] + grad(w["u0"])
        Fe = F / s
        J = Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0]
        Hinv = np.array([[Fe[1, 1], -Fe[1, 0]], [-Fe[0, 1], Fe[0, 0]]]) / J  # Fe^-T
        mu, lam = w["mu"], w["lam"]
        d = mu - lam * np.log(J)
        gu, gv = grad(u), grad(v)
        t1 = mu * np.einsum("ij...,ij...->...", gu, gv)
        t2 = lam * np.einsum("ij...,ij...->...", Hinv, gu) * np.einsum("ij...,ij...->...", Hinv, gv)
        t3 = d * np.einsum("ia...,ja...,jb...,ib...->...", Hinv, gu, Hinv, gv)
        return t1 + t2 + t3

    def assemble():
        return skfem.asm(
            tangent,
            basis,
            u0=basis.interpolate(u0),
            mu=_elem(basis, mu_e),
            lam=_elem(basis, lam_e),
            g=_elem(basis, g_e),
        )

    assemble()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        assemble()
        ts.append(time.perf_counter() - t)
    n = mesh.t.shape[1]
    return {
        "elements": int(n),
        "dofs": int(basis.N),
        "best_s": min(ts),
        "elements_per_s": n / min(ts),
        "version": skfem.__version__,
    }


def _elem(basis, vals):
    nq = basis.X.shape[1]
    return np.repeat(vals[:, None], nq, axis=1)


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", action="store_true", help="also time scikit-fem")
    a = ap.parse_args()
    res = {"table2": bench_table2()}
    model = _model()
    res["assembly_ours"] = bench_ours(model)
    if a.peer:
        res["assembly_scikit_fem"] = bench_skfem(model)
    ours = res["assembly_ours"]["elements_per_s"]
    peer = res.get("assembly_scikit_fem", {}).get("elements_per_s")
    emit(
        "bench_fe",
        res,
        [
            (
                "five flat-path points of a Table-2 model, slowest of three",
                max(m["wall_s"] for m in res["table2"]["models"]),
                "s",
                ("<=", 20),
            ),
            ("peak memory of the Table-2 models", res["table2"]["peak_rss_MB"], "MB", ("<=", 2048)),
            (
                "tangent assembly, elements per second",
                ours,
                "1/s",
                None if peer is None else (">=", peer),
            ),
        ],
        store,
    )
