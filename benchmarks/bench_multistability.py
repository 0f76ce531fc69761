"""Fig 9's two searches for stable states off the loading path, timed in one run (run on demand;
the figures are in the README's Performance table).

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python benchmarks/bench_multistability.py 7 2

Arguments: width L / L_crw, mesh level (the scene's: 4). The Fig 9 point (mu_f/mu_s = 10,
r_g = 2.5), the scene's dent spacings (3, 4, 5 and one dent per model), no nudging. Prints one
JSON line: the imperfection homotopy's and the deflated search's run times, the deflated
search's Newton runs and factorisations, and the stable states each found (pattern, stable
range, the other method where it found the state too).
"""

from __future__ import annotations

import json
import sys

from wrinkle.bilayer import Bilayer
from wrinkle.fe.element import DEFAULT_DEGREE
from wrinkle.path.bilayer import exploration_problem
from wrinkle.path.multistability import multistability
from wrinkle.path.span import growth_span


def main(width, level):
    loc, _, model, prob = exploration_problem(
        Bilayer(10.0, 2.5, 0.49), width, 30.0, level, DEFAULT_DEGREE
    )
    g0, g1 = growth_span(loc.g_f)
    res = multistability(prob, g0, g1, blocks=(3, 4, 5), nudge_deltas=(), method="both")
    stable = {
        m: [
            f"{f.stable_pattern} {f.g_from:.4f}-{f.g_to:.4f}"
            + (f" (also {f.also_found_by})" if f.also_found_by else "")
            for f in res.finds
            if f.method == m and f.new and f.stable_pattern
        ]
        for m in ("homotopy", "deflation")
    }
    print(
        json.dumps(
            {
                "width_over_lcrw": width,
                "mesh_level": level,
                "dofs": int(model.ndof),
                "homotopy_s": round(res.homotopy_runtime_s, 1),
                "deflation_s": round(res.deflation_runtime_s, 1),
                "deflation_over_homotopy": round(
                    res.deflation_runtime_s / res.homotopy_runtime_s, 2
                ),
                **{f"deflation_{k}": v for k, v in res.deflation_cost.items()},
                "stable_found": stable,
            }
        )
    )


if __name__ == "__main__":
    main(float(sys.argv[1]), int(sys.argv[2]))
