"""The other child of a point beyond B1, followed to its own next point and switched there.

``explore`` keeps, of two stable children of a point, the one that loses stability first; the
other stays in the tree as ``other child``. Where the two lose stability close together the
verdict after that next point could hang on the choice; this script says whether it does:
the exploration to ``max_depth = 3`` (observable path), then for every ``other child`` its
first loss of stability, the children there probed by ``explore``'s own ``probe_children``,
and their stability. Units: growths ``g_f`` (1), run time s.

    OMP_NUM_THREADS=1 python benchmarks/bench_other_child.py MU RG WIDTH LEVEL DEGREE

e.g. ``10 2 4 3 5`` (the p = 5 member at mu_f/mu_s = 10, r_g = 2, L = 4 L_crw). JSON on stdout.
"""

import json
import sys
import time

import wrinkle.path.explore as ex_mod
from wrinkle.bilayer import Bilayer
from wrinkle.path.bilayer import exploration_problem
from wrinkle.path.follow import Steps
from wrinkle.path.span import growth_span


def main(mu, rg, width, level, degree, amp_step=0.02):
    t0 = time.perf_counter()
    loc, _, model, prob = exploration_problem(Bilayer(mu, rg, 0.49), width, 30, level, degree)
    g0, g1 = growth_span(loc.g_f)
    ex = ex_mod.explore(prob, g0, g1, max_depth=3, log=None, crease_pathway=False)
    out = {
        "point": {"mu_ratio": mu, "growth_ratio": rg, "width": width},
        "level": level,
        "degree": degree,
        "dofs": model.ndof,
        "points": [
            {"label": p.label, "g_f": p.g_f, "mode": p.mode, "stable_branch": p.stable_branch}
            for p in ex.points
        ],
        "other_children": [],
    }
    for b in ex.branches:
        if b.role != "other child":
            continue
        lost = [e for e in b.branch.events if e.negative_before == 0 and e.negative_after > 0]
        if not lost:
            out["other_children"].append({"origin": b.origin, "loses_stability": None})
            continue
        ev = lost[0]
        rec = ex_mod.BifurcationRecord.from_event(prob, ev, "next", b.id, ex.points[0].waves, True)
        kids, _ = ex_mod.probe_children(prob, ev, rec.waves, Steps(g0, g1, amp_step=amp_step), True)
        out["other_children"].append(
            {
                "origin": b.origin,
                "loses_stability": ev.p,
                "mode": rec.mode,
                "children_stable": [bool(len(k.points) > 1 and k.points[-1].stable) for k in kids],
                "skipped": list(kids.skipped),
            }
        )
    out["runtime_s"] = time.perf_counter() - t0
    return out


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit("usage: bench_other_child.py MU RG WIDTH LEVEL DEGREE")
    a = sys.argv[1:]
    print(json.dumps(main(float(a[0]), float(a[1]), float(a[2]), int(a[3]), int(a[4])), indent=1))
