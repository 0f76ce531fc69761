"""Tensor-product Lagrange quadrilaterals of degree ``p`` (``(p + 1)^2`` nodes) and their
``(p + 1) x (p + 1)`` Gauss rule; ``p = 3`` is the project's 16-node bicubic element.

Local node ``a = i + (p + 1) j`` sits at ``(xi_i, eta_j)``, equispaced in ``[-1, 1]``. On a
rectangle the stiffness integrand ``dN_a/dX A dN_b/dX`` is a polynomial of degree ``2p`` in
each direction times the moduli: the ``p + 1``-point Gauss rule (exact to degree ``2p + 1``)
integrates its polynomial part exactly.

>>> import numpy as np
>>> N, dN, w = reference_element()
>>> bool(np.allclose(N.sum(axis=1), 1.0)) and N.shape == (16, 16) and dN.shape == (16, 16, 2)
True
"""

from __future__ import annotations

import numpy as np

#: the degrees the kernels are tested for (patch, tangent, flat state, inertia)
DEGREES = (2, 3, 4, 5, 6)
DEFAULT_DEGREE = 3


def check_degree(p) -> int:
    """``p`` as an int, or ``ValueError`` naming the supported range."""
    if int(p) != p or not DEGREES[0] <= p <= DEGREES[-1]:
        raise ValueError(
            f"element degree must be an integer in {DEGREES[0]}..{DEGREES[-1]}, got {p}"
        )
    return int(p)


def nodes_1d(p=DEFAULT_DEGREE) -> np.ndarray:
    """The ``p + 1`` equispaced nodes of the 1-D element in ``[-1, 1]``."""
    p = check_degree(p)
    return np.array([(2 * i - p) / p for i in range(p + 1)])


NODES_1D = nodes_1d(3)


def lagrange_1d(x, p=DEFAULT_DEGREE):
    """Values and derivatives of the ``p + 1`` Lagrange polynomials of degree ``p`` at ``x``."""
    nodes = nodes_1d(p)
    x = np.atleast_1d(np.asarray(x, float))
    n = nodes.size
    L = np.ones((x.size, n))
    dL = np.zeros((x.size, n))
    for i, xi in enumerate(nodes):
        others = np.delete(nodes, i)
        den = np.prod(xi - others)
        L[:, i] = np.prod(x[:, None] - others[None, :], axis=1) / den
        for m in range(n - 1):
            rest = np.delete(others, m)
            dL[:, i] += np.prod(x[:, None] - rest[None, :], axis=1) / den
    return L, dL


def reference_element(p=DEFAULT_DEGREE):
    """``N[q, a]``, ``dN[q, a, (dxi, deta)]`` at the ``(p + 1)^2`` Gauss points and the
    weights ``w[q]`` (point ``q = qi + (p + 1) qj``)."""
    p = check_degree(p)
    n = p + 1
    g, wg = np.polynomial.legendre.leggauss(n)
    L, dL = lagrange_1d(g, p)
    # outer products over (qj, qi) x (j, i): index q = qi + n qj, a = i + n j
    N = np.einsum("yj,xi->yxji", L, L).reshape(n * n, n * n)
    dxi = np.einsum("yj,xi->yxji", L, dL).reshape(n * n, n * n)
    deta = np.einsum("yj,xi->yxji", dL, L).reshape(n * n, n * n)
    w = np.outer(wg, wg).ravel()  # w[qi + n qj] = wg[qi] wg[qj]
    return N, np.stack([dxi, deta], axis=2), w
