"""Error against run time of the path-following stage.

One small exploration (the observable path to its ``max_depth``-th point) repeated over mesh
levels and step-size settings. Quantities: the pinpointed ``g_f`` of every observable point
(B1 sinusoidal, B2 period doubling, ... ) and the surface amplitude just before B2. The
reference is the finest mesh at the finest step setting; the B1 error is also measured
against the exact finite-model eigenvalue (finite-depth Stroh), which needs no reference run.
"""

from __future__ import annotations

import time

import numpy as np

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.bilayer import Bilayer
from wrinkle.datasets import variable
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.explore import explore, surface_amplitude


def one_run(bilayer: Bilayer, width, level, ds_factor, max_depth=2):
    """``(g_f of the observable points, amplitude at the last followed point, run time, dofs)``."""
    loc, Lc = sinusoidal_minimum(bilayer, "the path accuracy study")
    model = BilayerModel(bilayer, width * Lc, 30 * Lc, Lc, level)
    prob = BilayerProblem(model)
    t0 = time.perf_counter()
    ex = explore(
        prob,
        0.8 * loc.g_f,
        3.0 * loc.g_f,
        max_depth=max_depth,
        log=None,
        crease_pathway=False,
        ds_factor=ds_factor,
    )
    rt = time.perf_counter() - t0
    g = [p.g_f for p in ex.points if p.on_observable_path]
    last = ex.branches[-1].branch.points[-1]
    return g, surface_amplitude(prob, last.u, last.p), rt, model.ndof, model


#: the bilayer of the path-following accuracy study
PATH_ACCURACY_BILAYER = Bilayer(10.0, 1.0)


def path_accuracy(
    bilayer: Bilayer = PATH_ACCURACY_BILAYER,
    width=2.0,
    levels=(1, 2, 3),
    ds_factors=(0.5, 1.0, 2.0),
    max_depth=2,
):
    """Dataset over ``setting`` (mesh level x step factor) with the pinpointed growths of the
    first ``max_depth`` observable points, their errors and the run time."""
    import xarray as xr

    rows = []
    for lev in levels:
        for f in ds_factors:
            g, amp, rt, dofs, model = one_run(bilayer, width, lev, f, max_depth)
            n_b1 = int(round(2 * width))  # B1 has `width` waves: k = n pi / L with n = 2 width
            g1_exact = modal_growths(n_b1, model.length, model.depth, bilayer)[0]
            rows.append((lev, f, dofs, rt, g + [np.nan] * (max_depth - len(g)), amp, g1_exact))
    fine = [r for r in rows if r[0] == max(levels)]
    ref = min(fine, key=lambda r: r[1])
    G = np.array([r[4] for r in rows])
    err = (G - np.asarray(ref[4])) / np.asarray(ref[4])
    err_b1_exact = np.array([r[4][0] / r[6] - 1 for r in rows])

    return xr.Dataset(
        {
            "level": variable(("setting",), [r[0] for r in rows], "1", "FE mesh level"),
            "ds_factor": variable(("setting",), [r[1] for r in rows], "1", "step-size factor"),
            "dofs": variable(("setting",), [r[2] for r in rows], "1", "degrees of freedom"),
            "runtime": variable(("setting",), [r[3] for r in rows], "s", "exploration run time"),
            "g_f": variable(("setting", "point"), G, "1", "pinpointed g_f of B1, B2, ..."),
            "rel_err": variable(
                ("setting", "point"), err, "1", "relative error vs finest mesh, smallest step"
            ),
            "rel_err_b1_exact": variable(
                ("setting",), err_b1_exact, "1", "B1 error vs the exact finite-model eigenvalue"
            ),
            "amplitude_end": variable(
                ("setting",), [r[5] for r in rows], "1", "final amplitude / h_f"
            ),
        },
        attrs={
            "title": "path-following: pinpointed growth vs mesh level and step size",
            "mu_ratio": bilayer.mu_ratio,
            "growth_ratio": bilayer.growth_ratio,
            "width_over_lcrw": width,
            "reference": f"level {ref[0]}, ds factor {ref[1]:g}",
            "b1_waves": width,
        },
    )
