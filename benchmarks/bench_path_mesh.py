"""Which mesh parameter controls the path quantities beyond B1 (run on demand, ~10 min).

    python benchmarks/bench_path_mesh.py [--width 2] [--out path_mesh.tsv]

The exploration of the path accuracy study (mu_f/mu_s = 10, r_g = 1, L = 2 L_crw, depth
30 L_crw) on mesh variants that change one parameter of a level at a time: elements per
wavelength, film elements through the thickness, substrate grading. Prints (and writes) a
TSV: variant, parameters, dofs, B1, B2 with its mode, run time.
"""

from __future__ import annotations

import argparse
import sys
import time

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.fe.mesh import LEVELS, MeshLevel
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore

VARIANTS = {
    "level 2": LEVELS[2],
    "level 2, 2 film elements": MeshLevel(6, 2, 0.10, 1.32),
    "level 2, grading 1.18": MeshLevel(6, 1, 0.10, 1.18),
    "level 2, 8 per wave": MeshLevel(8, 1, 0.10, 1.32),
    "level 3, 1 film element": MeshLevel(8, 1, 0.07, 1.25),
    "level 3": LEVELS[3],
    "level 3, 3 film elements": MeshLevel(8, 3, 0.07, 1.25),
    "level 3, 11 per wave": MeshLevel(11, 2, 0.07, 1.25),
    "level 4": LEVELS[4],
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=2.0, help="L / L_crw")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    loc, Lc = sinusoidal_minimum(Bilayer(10.0, 1.0, 0.49), "bench_path_mesh")
    lines = ["variant\tper_wave\tn_film\tgrading\tdofs\tB1\tB2\tB2_mode\truntime_s"]
    print(lines[0], flush=True)
    for name, lv in VARIANTS.items():
        model = BilayerModel(Bilayer(10.0, 1.0, 0.49), args.width * Lc, 30 * Lc, Lc, lv)
        t0 = time.perf_counter()
        ex = explore(
            BilayerProblem(model), 0.8 * loc.g_f, 3 * loc.g_f, 2, log=None, crease_pathway=False
        )
        rt = time.perf_counter() - t0
        pts = [p for p in ex.points if p.on_observable_path]
        b2 = pts[1] if len(pts) > 1 else None
        row = (
            f"{name}\t{lv.per_wave}\t{lv.n_film}\t{lv.grading}\t{model.ndof}\t"
            f"{pts[0].g_f:.5f}\t{'' if b2 is None else f'{b2.g_f:.5f}'}\t"
            f"{'' if b2 is None else b2.mode}\t{rt:.1f}"
        )
        lines.append(row)
        print(row, flush=True)
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
