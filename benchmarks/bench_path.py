"""Benchmark of the continuation engine (run on demand; figures go into the README).

    python benchmarks/bench_path.py          # step overheads (about 1 min)
    python benchmarks/bench_path.py --full   # + one full exploration (about 3-5 min)
    python benchmarks/bench_path.py --level 4 --chord none   # finer mesh, plain chord

Model: mu_f/mu_s = 10, r_g = 1, L = 4 L_crw, depth 30 L_crw, mesh level 2 (a phase-diagram
point). Yardstick of the issue: the cost of an accepted pseudo-arclength step should exceed
one tangent assembly plus one factorisation by at most 30 %, on the flat path and on a
wrinkled branch; a full exploration (observable path + pathway to the crease) <= 5 min.
"""

from __future__ import annotations

import argparse
import math
import time

from wrinkle.analytic.critical import local_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Params, continuation, switch
from wrinkle.fe.linalg import factorise
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore

COUNT = [0]


def _counting(f):
    def wrapped(*a, **k):
        COUNT[0] += 1
        return f(*a, **k)

    return wrapped


# every factorisation of the engine goes through the problem's factorise()
BilayerProblem.factorise = _counting(BilayerProblem.factorise)


def unit_cost(model, u, g, n=5):
    model.evaluate(u, g)
    t = time.perf_counter()
    for _ in range(n):
        factorise(model.evaluate(u, g)["tangent"])
    return (time.perf_counter() - t) / n


def main(full=False, level=2, chord="broyden"):
    loc = local_minimum(Bilayer(10.0, 1.0))
    Lc = 2 * math.pi / loc.kh
    model = BilayerModel(Bilayer(10.0, 1.0), 4 * Lc, 30 * Lc, Lc, level=level)
    prob = BilayerProblem(model)
    g0 = 0.5 * loc.g_f
    out = {"dofs": model.ndof, "level": level, "chord_update": chord}
    out["assembly_plus_factorisation_s"] = unit = unit_cost(model, model.flat_state(g0), g0)
    # flat path
    prm = Params(
        ds=0.02 * loc.g_f,
        ds_max=0.02 * loc.g_f,
        p_max=0.95 * loc.g_f,
        max_steps=20,
        detect=False,
        chord_update=chord,
    )
    t = time.perf_counter()
    br = continuation(prob, prob.to_x(model.flat_state(g0)), g0, prm)
    per = (time.perf_counter() - t) / (len(br.points) - 1)
    out["flat_path"] = {"per_step_s": per, "overhead": per / unit - 1, "steps": len(br.points) - 1}
    # a wrinkled branch: switch at B1 (first point 0.02 h_f of amplitude), then 20 steps of
    # ~0.05 h_f of amplitude each, i.e. the explorations' starting step
    prm = Params(
        ds=0.05 * loc.g_f,
        ds_max=0.05 * loc.g_f,
        p_max=1.2 * loc.g_f,
        max_steps=40,
        stop_at_instability=True,
        chord_update=chord,
    )
    br = continuation(prob, prob.to_x(model.flat_state(0.9 * loc.g_f)), 0.9 * loc.g_f, prm)
    ev = br.events[0]
    per = abs(prob.surface_amplitude(ev.u + ev.null_vectors[0], ev.p, 4.0))
    sub = Params(
        ds=0.05 / per,
        ds_max=0.05 / per,
        ds_min=1e-12,
        max_steps=20,
        detect=False,
        chord_update=chord,
    )
    kid = switch(prob, ev, sub, eps=0.02 / per, max_steps=3, first_only=True)[0]
    start = kid.points[-1]
    unit_w = unit_cost(model, prob.to_u(start.u), start.p)
    n0 = COUNT[0]
    t = time.perf_counter()
    br = continuation(prob, start.u, start.p, sub, t0=start.tangent)
    per_step = (time.perf_counter() - t) / (len(br.points) - 1)
    out["wrinkled_branch"] = {
        "per_step_s": per_step,
        "overhead": per_step / unit_w - 1,
        "factorisations_per_step": (COUNT[0] - n0) / (len(br.points) - 1),
        "steps": len(br.points) - 1,
        "g_f_range": [start.p, br.points[-1].p],
    }
    if full:
        t = time.perf_counter()
        ex = explore(prob, 0.8 * loc.g_f, 0.45, log=None)
        out["full_exploration"] = {
            "runtime_s": time.perf_counter() - t,
            "points": [(p.label, round(p.g_f, 6), p.mode) for p in ex.points],
            "stop": ex.stop,
            "steps": sum(len(b.branch.points) - 1 for b in ex.branches),
        }
    return out


if __name__ == "__main__":
    from _store import emit, store_requested

    store = store_requested()
    ap = argparse.ArgumentParser()
    ap.add_argument("--full", action="store_true", help="also time one full exploration")
    ap.add_argument("--level", type=int, default=2, help="mesh level (default 2)")
    ap.add_argument(
        "--chord",
        choices=("broyden", "none"),
        default="broyden",
        help="the corrector's update of the previous factorisation (default broyden)",
    )
    a = ap.parse_args()
    out = main(a.full, a.level, a.chord)
    emit(
        "bench_path" + ("" if a.level == 2 else f"_level{a.level}"),
        out,
        [
            (
                f"flat path, level {a.level}: step over one assembly + factorisation",
                100 * out["flat_path"]["overhead"],
                "% overhead",
                ("<=", 30),
            ),
            (
                f"wrinkled branch, level {a.level}: factorisations per step",
                out["wrinkled_branch"]["factorisations_per_step"],
                "",
                ("<=", 1.5),
            ),
        ],
        store,
    )
