r"""Exact flat-path eigenvalues of the finite FE geometry (the finite model of docs/methods/fe.md).

Width ``L`` with sliding ends and a substrate of depth ``D`` whose bottom has ``u2 = 0``
(``t1 = 0``): the buckling modes of the homogeneous flat state separate exactly into
``u1 ~ sin(n pi X1/L)``, ``u2 ~ cos(n pi X1/L)`` with ``k = n pi/L`` (``n`` half-waves, i.e.
``n/2`` waves), and each ``n`` gives the roots of :func:`wrinkle.analytic.stroh.finite_depth_det`.
This is the reference the FE eigenvalues converge to; the half-space answer is different.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wrinkle.analytic.stroh import finite_depth_det
from wrinkle.bilayer import Bilayer
from wrinkle.material import lame_lambda


@njit(cache=True)
def _roots(kh, kd, r_m, r_g, lf, ls, g_hi, ratio, nmax, out):
    """First ``nmax`` roots in g_f (geometric scan with dip refinement by bisection)."""
    f0 = finite_depth_det(0.0, kh, kd, r_m, r_g, lf, ls)
    a, fa = 0.0, f0
    g = 1e-6
    found = 0
    while g <= g_hi and found < nmax:
        fg = finite_depth_det(g, kh, kd, r_m, r_g, lf, ls)
        if np.isnan(fg):
            break
        if fg * fa <= 0.0:
            lo, hi, flo = a, g, fa
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                fm = finite_depth_det(mid, kh, kd, r_m, r_g, lf, ls)
                if fm * flo <= 0.0:
                    hi = mid
                else:
                    lo, flo = mid, fm
                if hi - lo <= 1e-15 * hi:
                    break
            out[found] = 0.5 * (lo + hi)
            found += 1
        a, fa = g, fg
        g *= ratio
    return found


def modal_growths(n, length, depth, bilayer: Bilayer, nroots=1, g_hi=5.0, ratio=1.02):
    """Lowest ``nroots`` bifurcation growths ``g_f`` of mode ``n`` (half-waves over ``length``,
    lengths in ``h_f``), substrate depth ``depth``. NaN where fewer roots exist below g_hi."""
    if n < 1:
        raise ValueError("n (number of half-waves) must be >= 1")
    r_m = 1.0 / bilayer.mu_ratio
    k = n * math.pi / length
    out = np.full(nroots, np.nan)
    _roots(
        k,
        k * depth,
        r_m,
        bilayer.growth_ratio,
        lame_lambda(1.0, bilayer.nu),
        lame_lambda(r_m, bilayer.nu),
        g_hi,
        ratio,
        nroots,
        out,
    )
    return out


def flat_path_spectrum(length, depth, bilayer: Bilayer, count=5, n_max=None, nroots=2):
    """The first ``count`` exact flat-path bifurcation points of the finite model, sorted by
    ``g_f``: list of ``(g_f, n)`` with ``waves = n/2``."""
    if n_max is None:
        n_max = max(12, int(4 * length / 2 / math.pi * 1.5) + 10)
    pts = []
    for n in range(1, n_max + 1):
        for g in modal_growths(n, length, depth, bilayer, nroots):
            if np.isfinite(g):
                pts.append((float(g), n))
    pts.sort()
    return pts[:count]
