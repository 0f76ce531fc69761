"""Width minimisation: the FE critical state of the infinite bilayer (design card).

A model of width ``L`` holding one wave (mode ``n = 2`` half-waves) and a substrate of depth
``30 L`` (self-similar meshes, so ``g_f(L)`` is smooth) is analysed on its flat path; ``L`` is
varied by bounded Brent minimisation until the bifurcation growth is minimal. Then
``L_crw = L`` (one wave) and ``g_f,cr``, ``eps_cr`` are the FE critical state. Starting bracket
``[0.85, 1.2] L_crw`` of the exact local minimum (wider brackets reach widths whose
one-wave mode lies beyond the Biot point near the Biot threshold).
"""

from __future__ import annotations

import time

from scipy.optimize import minimize_scalar

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.fe.eigen import locate
from wrinkle.fe.mesh import DEFAULT_LEVEL
from wrinkle.fe.model import BilayerModel
from wrinkle.prestate import nominal_strain

DEPTH_PER_WIDTH = 30.0


def one_wave_growth(mu_ratio, growth_ratio, L, nu=0.49, level=DEFAULT_LEVEL):
    """FE bifurcation growth of the one-wave mode of a width-``L`` model."""
    depth = DEPTH_PER_WIDTH * L
    model = BilayerModel(mu_ratio, growth_ratio, L, depth, L, nu, level)
    g_ref = modal_growths(2, L, depth, mu_ratio, growth_ratio, nu)[0]
    g, _ = locate(model, 2, g_ref)
    return g, g_ref, model.ndof


def fe_width(mu_ratio, growth_ratio, nu=0.49, level=DEFAULT_LEVEL, xatol=1e-4):
    t0 = time.perf_counter()
    loc, L0 = sinusoidal_minimum(mu_ratio, growth_ratio, nu, "width minimisation")
    cache = {}

    def f(s):
        g, g_ref, ndof = one_wave_growth(mu_ratio, growth_ratio, s * L0, nu, level)
        cache[s] = (g, g_ref, ndof)
        return g

    res = minimize_scalar(f, bounds=(0.85, 1.2), method="bounded", options={"xatol": xatol})
    g, g_ref, ndof = cache.get(res.x) or (f(res.x), *cache[res.x][1:])
    return {
        "mu_ratio": mu_ratio,
        "growth_ratio": growth_ratio,
        "nu": nu,
        "L_crw_over_hf": res.x * L0,
        "g_f_cr": g,
        "eps_f_cr": nominal_strain(g),
        "eps_s_cr": nominal_strain(growth_ratio * g),
        "L_crw_exact": L0,
        "g_f_cr_exact": loc.g_f,
        "evaluations": int(res.nfev),
        "dofs": ndof,
        "level": level,
        "runtime_s": time.perf_counter() - t0,
    }
