r"""Banded symmetric matrices (LAPACK upper band storage ``ab[u + i - j, j] = K[i, j]``,
``i <= j``): element assembly and the ``U^T D U`` factorisation without pivoting.

``K = U^T D U`` (``U`` unit upper triangular with the band of ``K``) gives the inertia by
Sylvester's law of inertia: the number of negative eigenvalues is the number of negative
``d_j``. This is the stiffness-matrix "Sturm count" of structural codes; without pivoting it
exists while no leading principal minor vanishes, and :func:`ldl` reports a pivot below the
rounding level of its column instead of returning a wrong count.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wrinkle.rounding import EPS


@njit(cache=True)
def assemble(Ke, offsets, u, n):
    """Upper band of ``sum_e P_e^T Ke[e] P_e``: element ``e`` occupies the contiguous rows
    ``offsets[e] .. offsets[e] + m - 1``; returns ``ab`` of shape ``(u + 1, n)``."""
    ne, m, _ = Ke.shape
    ab = np.zeros((u + 1, n), dtype=Ke.dtype)
    for e in range(ne):
        o = offsets[e]
        for lj in range(m):
            j = o + lj
            for li in range(lj + 1):
                ab[u + li - lj, j] += Ke[e, li, lj]
    return ab


@njit(cache=True)
def ldl(ab):
    """``U^T D U`` of a real symmetric band matrix: returns ``(Ut, d, ok)``, the band of ``U``
    stored by columns (``Ut[j, u + k - j] = U[k, j]``, unit diagonal implied), and
    ``ok = False`` at a pivot whose modulus is below ``64 eps`` times its column's scale (the
    inertia would not be trustworthy)."""
    u = ab.shape[0] - 1
    n = ab.shape[1]
    Ut = np.zeros((n, u + 1))  # row j: U[j - u .. j - 1, j], then the diagonal slot
    Ud = np.zeros((n, u + 1))  # the same rows times d[k]
    d = np.zeros(n)
    tol = 64.0 * EPS  # a module constant: numba freezes it at compile time
    for j in range(n):
        for r in range(u + 1):
            Ut[j, r] = ab[r, j]  # K[j - u + r, j]: overwritten by U[k, j] below
    for j in range(n):
        # U[k, j] for k < j were finished when row k was the pivot row; now the pivot
        k0 = max(0, j - u)
        s = Ut[j, u]
        col = abs(s)
        for k in range(k0, j):
            t = Ut[j, u + k - j] * Ud[j, u + k - j]
            s -= t
            col += abs(t)
        if s == 0.0 or abs(s) <= tol * col:
            return Ut, d, False
        d[j] = s
        Ut[j, u] = 1.0
        # row j of U: U[j, i] = (K[j, i] - sum_k U[k, j] d_k U[k, i]) / d_j, i in (j, j+u]
        for i in range(j + 1, min(n, j + u + 1)):
            t = Ut[i, u + j - i]  # K[j, i]
            lo = max(0, i - u)
            for k in range(lo, j):
                t -= Ud[j, u + k - j] * Ut[i, u + k - i]
            Ut[i, u + j - i] = t / s
            Ud[i, u + j - i] = t
    return Ut, d, True


@njit(cache=True)
def ldl_solve(Ut, d, b):
    """``x`` with ``U^T D U x = b`` (``Ut``, ``d`` from :func:`ldl`)."""
    w = Ut.shape[1] - 1
    n = Ut.shape[0]
    x = b.copy()
    for j in range(n):  # U^T y = b: y_j = b_j - sum_k U[k, j] y_k
        s = x[j]
        for k in range(max(0, j - w), j):
            s -= Ut[j, w + k - j] * x[k]
        x[j] = s
    for j in range(n):
        x[j] /= d[j]
    for i in range(n - 1, -1, -1):  # U x = z, column-oriented: subtract column i
        xi = x[i]
        for k in range(max(0, i - w), i):
            x[k] -= Ut[i, w + k - i] * xi
    return x


@njit(cache=True)
def quadratic_band(H0, H1, H2, q, out):
    """``out = H0 + q H1 + q^2 H2`` elementwise in one pass (``out`` in any layout, e.g.
    the column-major one LAPACK factorises without a copy)."""
    for j in range(H0.shape[1]):
        for r in range(H0.shape[0]):
            out[r, j] = H0[r, j] + q * (H1[r, j] + q * H2[r, j])
    return out


def matvec(ab, x):
    """``K x`` from the upper band (a check of the storage; not in a hot path)."""
    u = ab.shape[0] - 1
    n = ab.shape[1]
    y = ab[u] * x
    for r in range(u):
        s = u - r  # super-diagonal s: ab[r, j] = K[j - s, j]
        y[: n - s] += ab[r, s:] * x[s:]
        y[s:] += np.conj(ab[r, s:]) * x[: n - s]
    return y


__all__ = ["assemble", "ldl", "ldl_solve", "matvec", "quadratic_band"]
