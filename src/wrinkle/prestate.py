"""Homogeneous growth pre-state of one layer (docs/methods/analytic.md: the grown state).

Ends restrained horizontally (total stretch 1 in X1), top traction free, so in each layer
``F = diag(1, lambda2)`` and ``Fe = diag(1/(1+g), b)`` with ``b`` the root of::

    mu (b^2 - 1) + lambda ln(b/(1+g)) = 0

Nominal strain ``eps = g/(1+g)``. Everything here is per layer; the bilayer takes ``g_f`` in
the film and ``g_s = r_g g_f`` in the substrate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit


@njit(cache=True)
def vertical_elastic_stretch(g, mu, lam):
    """Elastic stretch ``b`` in X2 of a layer grown by ``g`` with ``F11 = 1`` and ``P22 = 0``.

    Solves ``h(b) = mu (b^2 - 1) + lam ln(b/(1+g)) = 0`` by safeguarded Newton; ``h`` is
    increasing in ``b`` so the root is unique. Exact for ``lam = 0`` (``b = 1``).
    """
    a = 1.0 / (1.0 + g)
    # incompressible guess b = 1/a, compressible guess b = 1; start from the weighted mean
    wt = lam / (lam + mu)
    b = wt / a + (1.0 - wt)
    lo, hi = 1e-12, 1e12
    for _ in range(100):
        h = mu * (b * b - 1.0) + lam * math.log(b * a)
        if h > 0.0:
            hi = min(hi, b)
        else:
            lo = max(lo, b)
        dh = 2.0 * mu * b + lam / b
        step = h / dh
        bn = b - step
        if bn <= lo or bn >= hi:
            bn = 0.5 * (lo + hi) if hi < 1e12 else 2.0 * b
        if abs(bn - b) <= 1e-15 * b:
            b = bn
            break
        b = bn
    return b


def nominal_strain(g):
    """Nominal (engineering) compressive strain ``eps = g/(1+g) = 1 - 1/(1+g)``."""
    return g / (1.0 + g)


def growth_from_strain(eps):
    """Inverse of :func:`nominal_strain`: ``g = eps/(1 - eps)``."""
    return eps / (1.0 - eps)


@dataclass(frozen=True)
class LayerPrestate:
    """Pre-state of a layer: growth ``g``, elastic stretches ``a = 1/(1+g)``, ``b``."""

    g: float
    a: float
    b: float
    lambda2: float  # total vertical stretch (1+g) b
    eps: float  # nominal strain g/(1+g)


def layer_prestate(g: float, mu: float, lam: float) -> LayerPrestate:
    """Homogeneous pre-state of a layer grown by ``g`` (``g > -1``)."""
    if not g > -1.0:
        raise ValueError(f"growth factor must exceed -1, got {g}")
    b = vertical_elastic_stretch(g, mu, lam)
    return LayerPrestate(g=g, a=1.0 / (1.0 + g), b=b, lambda2=(1.0 + g) * b, eps=nominal_strain(g))
