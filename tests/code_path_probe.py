"""Print, as JSON, the numbers that must not depend on the CPU's MKL code path or the solver.

Run by ``tests/test_code_paths.py`` in fresh processes (``MKL_CBWR`` and ``WRINKLE_SOLVER`` are
read once, when MKL and the solver are first loaded): the flat-path points of Table 2 (16-node
level 3, depth 30 L_crw: the same solver path at a third of the production's cost, five
processes per run) and, on the scene's production discretisation, the width minimisation that
failed on an AVX-512 machine (mu_f/mu_s = 50, g_s/g_f = 20, close to its Biot threshold 20.75,
where the flat-path root is noisiest).
"""

import json
import sys
from pathlib import Path

import yaml

from wrinkle.bilayer import Bilayer
from wrinkle.fe import pardiso
from wrinkle.fe.families import MEMBERS, PRODUCTION
from wrinkle.fe.studies import table2
from wrinkle.fe.width import fe_width

ROOT = Path(__file__).resolve().parents[1]
LEVEL = 3


def main():
    pv = yaml.safe_load((ROOT / "reference" / "paper_values.yaml").read_text())
    rows = pv["table2"]
    ds = table2(2.5, [r["growth_ratio"] for r in rows], [r["L_over_hf"] for r in rows], 0.49, LEVEL)
    production = MEMBERS[PRODUCTION]
    w = fe_width(Bilayer(50.0, 20.0, 0.49), production.level, degree=production.degree)
    json.dump(
        {
            "solver": "pardiso" if pardiso.available() else "superlu",
            "table2_g_f": ds["g_f"].values.tolist(),
            "L_crw": w["L_crw_over_hf"],
            "L_crw_error": w["L_crw_error"],
            "g_f_cr": w["g_f_cr"],
            "g_f_cr_noise": w["g_f_cr_noise"],
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
