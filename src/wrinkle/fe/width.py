"""Width minimisation: the FE critical state of the infinite bilayer (design card).

A model of width ``L`` holding one wave (mode ``n = 2`` half-waves) and a substrate of depth
``30 L`` (self-similar meshes, so ``g_f(L)`` is smooth) is analysed on its flat path; ``L`` is
varied by bounded Brent minimisation until the bifurcation growth is near its minimum
(starting bracket ``[0.85, 1.2] L_crw`` of the exact local minimum: wider brackets reach widths
whose one-wave mode lies beyond the Biot point near the Biot threshold).

Brent alone cannot place the minimiser better than ``sqrt(2 delta_g / g'')``: the flat-path
root carries a rounding noise ``delta_g`` (up to ~1e-10 relative near a Biot threshold,
:mod:`wrinkle.fe.eigen`), so the minimiser would move by ~1e-5 between MKL code paths. The
minimum is therefore placed by differences over a wider stencil, where ``g`` changes by far
more than its noise: quartics through ``g`` at ``L_0 (1 + t h)``, ``t = -2..2``, for ``h`` and
``2 h`` (``h = 2.5e-3``, seven evaluations around Brent's ``L_0``); ``L_crw`` is the quartic's
minimiser for ``h`` and ``L_crw_error = |L_crw(h) - L_crw(2h)|`` bounds its truncation error
(``O(h^4)`` near the centre of the symmetric stencil, 16x larger for ``2h``: the difference
overestimates the fine error about 15x; stencils are recentred on a minimiser farther than
``h/2`` from their centre, see :func:`stencil_minimiser`) plus the effect of the roots' noise
on the fine quartic's minimiser. ``g_f,cr`` is the FE value at ``L_crw``, ``g_f_cr_noise``
its rounding resolution.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import minimize_scalar

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.bilayer import Bilayer
from wrinkle.fe.eigen import bracket_root
from wrinkle.fe.element import DEFAULT_DEGREE
from wrinkle.fe.families import identity
from wrinkle.fe.mesh import DEFAULT_LEVEL
from wrinkle.fe.model import BilayerModel
from wrinkle.prestate import nominal_strain

DEPTH_PER_WIDTH = 30.0
STENCIL_STEP = 2.5e-3  # relative spacing h of the minimiser's stencil (module docstring)


class WidthError(RuntimeError):
    pass


def one_wave_root(bilayer: Bilayer, L, level=DEFAULT_LEVEL, degree=DEFAULT_DEGREE):
    """The located one-wave flat-path point of a width-``L`` model (:class:`FlatRoot`), the
    exact finite-model value and the model's dofs (mesh ``level``, element ``degree``)."""
    depth = DEPTH_PER_WIDTH * L
    model = BilayerModel(bilayer, L, depth, L, level, degree=degree)
    g_ref = modal_growths(2, L, depth, bilayer)[0]
    return bracket_root(model, 2, g_ref), g_ref, model.ndof


def one_wave_growth(bilayer: Bilayer, L, level=DEFAULT_LEVEL, degree=DEFAULT_DEGREE):
    """FE bifurcation growth of the one-wave mode of a width-``L`` model."""
    root, g_ref, ndof = one_wave_root(bilayer, L, level, degree)
    return root.g, g_ref, ndof


def _quartic_vertex(t, y, x0):
    """Relative offset of the minimiser of the quartic through ``(t, y)`` nearest ``t = 0``
    (``None`` if it has none within the stencil)."""
    d = np.polyder(np.polyfit(t, y, 4))
    span = np.abs(t).max()
    roots = [r.real for r in np.roots(d) if abs(r.imag) <= 1e-9 * span]
    inside = [r for r in roots if abs(r) <= span and np.polyval(np.polyder(d), r) > 0]
    return min(inside, key=abs) if inside else None


def stencil_minimiser(f, x0, h, recentre=2):
    """Minimiser of ``f`` near ``x0`` from quartics through ``f(x0 (1 + t h))`` and
    ``f(x0 (1 + 2 t h))``, ``t = -2..2`` (module docstring). ``f`` returns ``(value, noise)``.
    Returns ``(x, error)``: the fine stencil's minimiser and a bound on its error, the
    coarse-fine difference (truncation) plus the effect of the values' noise (each value moved
    by its noise, the vertex's first-order change summed in absolute value).

    The truncation bound holds for a minimiser within ``h/2`` of the centre: the derivative of
    the interpolation error is proportional to ``5 d^4 - 15 h^2 d^2 + 4 h^4`` at an offset ``d``
    (``h -> 2h`` for the coarse stencil), so coarse and fine errors have the same sign and
    equal size at ``d = 1.15 h``, where their difference would vanish. A minimiser farther out
    than ``h/2`` recentres the stencils on it (at most ``recentre`` times)."""
    t = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])
    evals = {k: f(x0 * (1 + k * h)) for k in (-4, -2, -1, 0, 1, 2, 4)}

    def stencil(m):
        y = np.array([evals[int(k * m)][0] for k in t])
        noise = np.array([evals[int(k * m)][1] for k in t])
        tm = t * m * h
        v = _quartic_vertex(tm, y, x0)
        if v is None:
            raise WidthError(
                f"no minimum of g_f(L) within {2 * m * h:.2g} (relative) of L = {x0:.8g} "
                f"L_crw(exact): g_f = {', '.join(f'{x:.12g}' for x in y)}"
            )
        spread = 0.0
        for i in range(t.size):
            dy = np.zeros_like(y)
            dy[i] = noise[i]
            w = _quartic_vertex(tm, y + dy, x0)
            spread += abs(w - v) if w is not None else math.inf
        return v, spread

    fine, noise_fine = stencil(1)
    if abs(fine) > 0.5 * h and recentre > 0:
        return stencil_minimiser(f, x0 * (1 + fine), h, recentre - 1)
    coarse, _ = stencil(2)
    return x0 * (1 + fine), x0 * (abs(fine - coarse) + noise_fine)


def fe_width(bilayer: Bilayer, level=DEFAULT_LEVEL, xatol=1e-3, degree=DEFAULT_DEGREE):
    """``L_crw``: the width ``L`` of a one-wave model (depth ``DEPTH_PER_WIDTH L``) that
    minimises its one-wave flat-path growth ``g_f(L)`` (bounded Brent on ``[0.85, 1.2]`` of
    the exact ``L_crw``, to ``xatol``, then :func:`stencil_minimiser`), on mesh ``level``
    with elements of ``degree``; the summary with the discretisation's
    :func:`~wrinkle.fe.families.identity`."""
    t0 = time.perf_counter()
    loc, L0 = sinusoidal_minimum(bilayer, "width minimisation")
    cache = {}

    def f(s):
        if s not in cache:
            cache[s] = one_wave_root(bilayer, s * L0, level, degree)
        return cache[s][0].g

    def g_and_noise(s):
        f(s)
        return cache[s][0].g, cache[s][0].noise

    res = minimize_scalar(f, bounds=(0.85, 1.2), method="bounded", options={"xatol": xatol})
    s_cr, s_err = stencil_minimiser(g_and_noise, res.x, STENCIL_STEP)
    root, g_ref, ndof = one_wave_root(bilayer, s_cr * L0, level, degree)
    g = root.g
    return {
        "mu_ratio": bilayer.mu_ratio,
        "growth_ratio": bilayer.growth_ratio,
        "nu": bilayer.nu,
        "L_crw_over_hf": s_cr * L0,
        "L_crw_error": s_err * L0,
        "L_crw_brent": res.x * L0,
        "g_f_cr": g,
        "g_f_cr_noise": root.noise,
        "eps_f_cr": nominal_strain(g),
        "eps_s_cr": nominal_strain(bilayer.growth_ratio * g),
        "L_crw_exact": L0,
        "g_f_cr_exact": loc.g_f,
        "evaluations": len(cache) + 1,
        "dofs": ndof,
        **identity(level, degree),
        "runtime_s": time.perf_counter() - t0,
    }
