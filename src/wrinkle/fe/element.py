"""The 16-node bicubic Lagrange quadrilateral (4x4 nodes) and its 4x4 Gauss rule.

Local node ``a = i + 4 j`` sits at ``(xi_i, eta_j)``, ``xi, eta in {-1, -1/3, 1/3, 1}``.

>>> import numpy as np
>>> N, dN, w = reference_element()
>>> bool(np.allclose(N.sum(axis=1), 1.0)) and N.shape == (16, 16) and dN.shape == (16, 16, 2)
True
"""

from __future__ import annotations

import numpy as np

NODES_1D = np.array([-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0])


def lagrange_1d(x):
    """Values and derivatives of the four cubic Lagrange polynomials at points ``x``."""
    x = np.atleast_1d(x)
    L = np.ones((x.size, 4))
    dL = np.zeros((x.size, 4))
    for i, xi in enumerate(NODES_1D):
        others = [xj for j, xj in enumerate(NODES_1D) if j != i]
        den = np.prod([xi - xj for xj in others])
        L[:, i] = np.prod([x - xj for xj in others], axis=0) / den
        for m in range(3):
            rest = [others[r] for r in range(3) if r != m]
            dL[:, i] += np.prod([x - xj for xj in rest], axis=0) / den
    return L, dL


def reference_element():
    """``N[q, a]``, ``dN[q, a, (dxi, deta)]`` at the 16 Gauss points and weights ``w[q]``."""
    g, wg = np.polynomial.legendre.leggauss(4)
    L, dL = lagrange_1d(g)
    N = np.zeros((16, 16))
    dN = np.zeros((16, 16, 2))
    w = np.zeros(16)
    for qj in range(4):
        for qi in range(4):
            q = qi + 4 * qj
            w[q] = wg[qi] * wg[qj]
            for j in range(4):
                for i in range(4):
                    a = i + 4 * j
                    N[q, a] = L[qi, i] * L[qj, j]
                    dN[q, a, 0] = dL[qi, i] * L[qj, j]
                    dN[q, a, 1] = L[qi, i] * dL[qj, j]
    return N, dN, w
