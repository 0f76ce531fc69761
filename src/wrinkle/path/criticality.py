"""The FE's super/subcritical verdict at the first sinusoidal bifurcation (Fig 6's FE
points): :func:`fe_verdict` at one bilayer, :func:`fe_verdicts` the sweep on both sides of
the analytic c1 = 0 boundary.

A model of width ``L = 0.5 L_crw`` (half a wave: the sinusoidal mode is ``n = 1``, the Biot
mode cannot form) and depth ``30 L_crw`` is followed along its flat path with the
continuation engine; at the first bifurcation the engine switches onto the bifurcated branch
and follows it a few steps. The verdict is the sign of ``c1_FE``, the slope of ``g_f`` against
``A_s^2`` on that branch (supercritical if positive), with the stability (inertia) of the
branch points reported beside it.
"""

from __future__ import annotations

import os
import time

import numpy as np
import xarray as xr

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Params, continuation, switch
from wrinkle.datasets import single_threaded_pool, variable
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


def _verdict_pair(args):
    from wrinkle.analytic import weakly_nonlinear as wn

    m, nu, delta = args
    rc = wn.c1_boundary(m, nu)
    lo = fe_verdict(Bilayer(m, rc * (1 - delta), nu))
    hi = fe_verdict(Bilayer(m, rc * (1 + delta), nu))
    return rc, lo, hi


def fe_verdicts(mu_ratios, nu=0.49, delta=0.02, workers=2) -> xr.Dataset:
    """FE super/subcritical verdicts (L = 0.5 L_crw) at ``(1 -+ delta)`` times the analytic
    c1 = 0 growth ratio of each stiffness ratio (Fig 6 FE points)."""
    t0 = time.perf_counter()
    jobs = [(float(m), nu, delta) for m in mu_ratios]
    if workers > 1:
        os.environ["NUMBA_NUM_THREADS"] = "1"
        with single_threaded_pool(workers) as ex:
            out = list(ex.map(_verdict_pair, jobs))
    else:
        out = [_verdict_pair(j) for j in jobs]
    mu = np.asarray(mu_ratios, float)

    def col(side, key):
        return [o[1 if side == "lo" else 2][key] for o in out]

    v = {
        "growth_ratio_c1": variable(
            ("mu_ratio",), [o[0] for o in out], "1", "analytic c1 = 0 growth ratio"
        )
    }
    for side, word in (("lo", "below"), ("hi", "above")):
        v[f"growth_ratio_{side}"] = variable(
            ("mu_ratio",),
            col(side, "growth_ratio"),
            "1",
            f"growth ratio {word} the analytic boundary",
        )
        v[f"c1_fe_{side}"] = variable(
            ("mu_ratio",),
            col(side, "c1_fe"),
            "1",
            f"FE slope dg/dA_s^2 of the bifurcated branch ({word})",
        )
        v[f"supercritical_{side}"] = variable(
            ("mu_ratio",),
            np.array(col(side, "supercritical"), int),
            "1",
            f"FE verdict {word}: 1 supercritical, 0 sub",
        )
        v[f"stable_{side}"] = variable(
            ("mu_ratio",),
            np.array(col(side, "branch_stable"), int),
            "1",
            f"bifurcated branch stable ({word})",
        )
    ds = xr.Dataset(
        v, coords={"mu_ratio": ("mu_ratio", mu, {"units": "1", "long_name": "mu_f/mu_s"})}
    )
    ds.attrs.update(
        nu=float(nu),
        delta=float(delta),
        width_over_lcrw=0.5,
        depth_over_lcrw=30.0,
        title="FE super/subcritical verdicts (Fig 6)",
        runtime_s=time.perf_counter() - t0,
    )
    return ds
