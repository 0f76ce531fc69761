"""Benchmark of the continuation engine (run on demand; figures go into the README).

    python benchmarks/bench_path.py

Cost of an accepted pseudo-arclength step on the flat path of a phase-diagram model
(mu_f/mu_s = 10, r_g = 1, L = 4 L_crw, depth 30 L_crw, mesh level 2) against the cost of one
tangent assembly plus one factorisation (the issue's yardstick: overhead <= 30 %).
"""

from __future__ import annotations

import json
import math
import time

from wrinkle.analytic.critical import local_minimum
from wrinkle.fe.linalg import factorise
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.continuation import Params, continuation


def main():
    loc = local_minimum(10.0, 1.0)
    Lc = 2 * math.pi / loc.kh
    model = BilayerModel(10.0, 1.0, 4 * Lc, 30 * Lc, Lc, level=2)
    prob = BilayerProblem(model)
    g = 0.5 * loc.g_f
    u = model.flat_state(g)
    model.evaluate(u, g)
    t = time.perf_counter()
    for _ in range(5):
        factorise(model.evaluate(u, g)["tangent"])
    unit = (time.perf_counter() - t) / 5
    prm = Params(
        ds=0.02 * loc.g_f, ds_max=0.02 * loc.g_f, p_max=0.95 * loc.g_f, max_steps=20, detect=False
    )
    t = time.perf_counter()
    br = continuation(prob, prob.to_x(model.flat_state(0.5 * loc.g_f)), 0.5 * loc.g_f, prm)
    per_step = (time.perf_counter() - t) / (len(br.points) - 1)
    return {
        "dofs": model.ndof,
        "assembly_plus_factorisation_s": unit,
        "per_step_s": per_step,
        "overhead": per_step / unit - 1,
        "steps": len(br.points) - 1,
    }


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
