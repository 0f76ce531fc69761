"""FE super/subcritical verdict of the first sinusoidal bifurcation (Fig 6 FE points).

A model of width ``L = 0.5 L_crw`` (half a wave: the sinusoidal mode is ``n = 1``, the Biot
mode cannot form) and depth ``30 L_crw`` is followed along its flat path with the
continuation engine; at the first bifurcation the engine switches onto the bifurcated branch
and follows it a few steps. The verdict is the sign of ``c1_FE``, the slope of ``g_f`` against
``A_s^2`` on that branch (supercritical if positive), with the stability (inertia) of the
branch points reported beside it.
"""

from __future__ import annotations

import time

import numpy as np

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Params, continuation, switch
from wrinkle.fe.mesh import DEFAULT_LEVEL
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem


def fe_verdict(
    bilayer: Bilayer,
    width_over_lcrw=0.5,
    depth_over_lcrw=30.0,
    level=DEFAULT_LEVEL,
    amplitude=0.004,
    steps=5,
):
    t0 = time.perf_counter()
    loc, Lcrw = sinusoidal_minimum(bilayer, "the FE verdict")
    L = width_over_lcrw * Lcrw
    model = BilayerModel(bilayer, L, depth_over_lcrw * Lcrw, Lcrw, level)
    prob = BilayerProblem(model)
    g0 = 0.8 * loc.g_f
    br = continuation(
        prob,
        prob.to_x(model.flat_state(g0)),
        g0,
        Params(ds=0.05 * loc.g_f, ds_max=0.1 * loc.g_f, p_max=1.1 * loc.g_f, max_steps=60),
    )
    b1 = next(e for e in br.events if e.kind == "bifurcation")
    waves = 1.0 / (2 * width_over_lcrw)  # waves of period L_crw over L... in units of L
    per = abs(prob.surface_amplitude(b1.u + b1.null_vectors[0], b1.p, 0.5))
    kids = switch(
        prob,
        b1,
        Params(
            ds=0.75 * amplitude / per,
            ds_max=amplitude / per,
            ds_min=1e-12,
            max_steps=steps,
            detect=False,
        ),
        eps=amplitude / per,
    )
    kid = kids[0]
    A = np.array([prob.surface_amplitude(pt.u, pt.p, 0.5) for pt in kid.points])
    dg = np.array([pt.p for pt in kid.points]) - b1.p
    c1_fe = float(np.polyfit(A**2, dg, 1)[0])
    return {
        "mu_ratio": bilayer.mu_ratio,
        "growth_ratio": bilayer.growth_ratio,
        "g_f_b1": b1.p,
        "g_f_exact_halfspace": loc.g_f,
        "c1_fe": c1_fe,
        "supercritical": c1_fe > 0,
        "branch_stable": bool(all(pt.stable for pt in kid.points[1:])),
        "dofs": model.ndof,
        "waves": waves,
        "runtime_s": time.perf_counter() - t0,
    }
