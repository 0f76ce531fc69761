"""The FE model's period doubling B2 under mesh refinement, against the Bloch reference (run on
demand; the table is in the README's Bloch section).

    python benchmarks/bench_fe_b2.py 10 1 1 L3 L4 L5 L6

Arguments: mu_f/mu_s, r_g, width L / L_crw (L = 1 admits q = k/2 with sliding ends, the
cheapest model with the doubling mode), then mesh names: L3, L4 are the project's levels 3
and 4; L5 (16 elements per wavelength, 3 film rows) and L6 (22, 4) are finer; L0-L2 the
coarser levels. A suffix ``pN`` sets the element degree (default 3, the 16-node element):
``L2p5`` is level 2 with quintic elements.
"""

from __future__ import annotations

import json
import sys
import time

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.fe.mesh import LEVELS, MeshLevel
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore
from wrinkle.path.span import growth_span

MESHES = {
    "L0": LEVELS[0],
    "L1": LEVELS[1],
    "L2": LEVELS[2],
    "L3": LEVELS[3],
    "L4": LEVELS[4],
    "L5": MeshLevel(per_wave=16, n_film=3, h0_per_wave=0.035, grading=1.13),
    "L6": MeshLevel(per_wave=22, n_film=4, h0_per_wave=0.025, grading=1.1),
}


def main(mu, rg, width, names, nu=0.49):
    loc, lcrw = sinusoidal_minimum(Bilayer(mu, rg, nu))
    for name in names:
        mesh, _, degree = name.partition("p")
        model = BilayerModel(
            Bilayer(mu, rg, nu),
            width * lcrw,
            30 * lcrw,
            lcrw,
            MESHES[mesh],
            degree=int(degree or 3),
        )
        t = time.perf_counter()
        ex = explore(
            BilayerProblem(model),
            *growth_span(loc.g_f),  # `wrinkle path`'s span (its defaults)
            max_depth=2,
            max_steps=150,
            crease_pathway=False,
        )
        pts = [
            {"label": r.label, "g_f": r.g_f, "mode": r.mode, "waves": r.waves} for r in ex.points
        ]
        row = {
            "mesh": name,
            "degree": model.degree,
            "dofs": model.ndof,
            "runtime_s": time.perf_counter() - t,
            "points": pts,
        }
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4:])
