"""numba kernels: element energy, residual and tangent of the grown bilayer (total Lagrangian).

At each Gauss point of a rectangular element of ``n_a = (p + 1)^2`` nodes ``F = I + grad u``
and the material law of :mod:`wrinkle.material` (``Wbar``, ``dWbar/dF``, ``d2Wbar/dF2`` with
the growth of the element's layer) give::

    E_e = sum_q w_q |J| Wbar(F),   r_ai = sum_q w_q |J| P_iA dN_a/dX_A,
    K_aibj = sum_q w_q |J| dN_a/dX_A A_iAjB dN_b/dX_B

Element dof ``2 a + i`` (node ``a``, component ``i``); the node count comes from the shape
arrays, so one compiled kernel serves every degree. Elements run in parallel (prange); the
result blocks are scattered into the CSR data by :func:`scatter_add`.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from wrinkle.material import grown_law_into, moduli_grown, piola_grown


@njit(cache=True)
def _gradients(dNr, hx, hy):
    g = np.empty(dNr.shape)
    for q in range(dNr.shape[0]):
        for a in range(dNr.shape[1]):
            g[q, a, 0] = dNr[q, a, 0] * 2.0 / hx
            g[q, a, 1] = dNr[q, a, 1] * 2.0 / hy
    return g


@njit(cache=True)
def _deformation_into(F, dN, ue, q):
    """``F = I + grad u`` at Gauss point ``q`` into the 2x2 ``F``."""
    F[0, 0] = 1.0
    F[0, 1] = 0.0
    F[1, 0] = 0.0
    F[1, 1] = 1.0
    for a in range(dN.shape[1]):
        for i in range(2):
            F[i, 0] += ue[a, i] * dN[q, a, 0]
            F[i, 1] += ue[a, i] * dN[q, a, 1]


@njit(cache=True, parallel=True)
def element_blocks(u_el, hx, hy, g_el, mu_el, lam_el, dNr, wq, want_k):
    """Energy ``(n_el,)``, residual ``(n_el, 2 n_a)``, tangent ``(n_el, 2 n_a, 2 n_a)`` and
    ``dR/dg`` at fixed ``u`` per unit layer growth ``(n_el, 2 n_a)`` (both if want_k; multiply
    the latter by the layer's growth factor), and the minimum ``det F`` over the Gauss
    points."""
    n_el = u_el.shape[0]
    na = dNr.shape[1]
    E = np.zeros(n_el)
    R = np.zeros((n_el, 2 * na))
    K = np.zeros((n_el, 2 * na, 2 * na)) if want_k else np.zeros((1, 1, 1))
    Rg = np.zeros((n_el, 2 * na)) if want_k else np.zeros((1, 1))
    jmin = np.full(n_el, np.inf)
    for e in prange(n_el):
        dN = _gradients(dNr, hx[e], hy[e])
        detj = 0.25 * hx[e] * hy[e]
        g, mu, lam = g_el[e], mu_el[e], lam_el[e]
        F = np.empty((2, 2))
        P = np.empty((2, 2))
        A = np.empty((2, 2, 2, 2))
        for q in range(wq.size):
            _deformation_into(F, dN, u_el[e], q)
            J = F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]
            jmin[e] = min(jmin[e], J)
            wt = wq[q] * detj
            if J <= 0.0:
                E[e] = np.inf
                continue
            E[e] += wt * grown_law_into(F, g, mu, lam, P, A, want_k)
            for a in range(na):
                for i in range(2):
                    R[e, 2 * a + i] += wt * (P[i, 0] * dN[q, a, 0] + P[i, 1] * dN[q, a, 1])
            if want_k:
                # dPbar/dg = P(Fe) - A(Fe) : Fe, Fe = F/(1+g) (see element_dr_dg)
                s = 1.0 + g
                for i in range(2):
                    for aa in range(2):
                        d = P[i, aa] / s
                        for j in range(2):
                            for bb in range(2):
                                d -= A[i, aa, j, bb] * F[j, bb] / s
                        for n in range(na):
                            Rg[e, 2 * n + i] += wt * d * dN[q, n, aa]
                # contract with the material index of the test function first; the blocks
                # b >= a only (A_iAjB = A_jBiA: K is symmetric), mirrored below
                for a in range(na):
                    for i in range(2):
                        ca = wt * dN[q, a, 0]
                        cb = wt * dN[q, a, 1]
                        c00 = A[i, 0, 0, 0] * ca + A[i, 1, 0, 0] * cb
                        c01 = A[i, 0, 0, 1] * ca + A[i, 1, 0, 1] * cb
                        c10 = A[i, 0, 1, 0] * ca + A[i, 1, 1, 0] * cb
                        c11 = A[i, 0, 1, 1] * ca + A[i, 1, 1, 1] * cb
                        r = 2 * a + i
                        for b in range(a, na):
                            d0 = dN[q, b, 0]
                            d1 = dN[q, b, 1]
                            K[e, r, 2 * b] += c00 * d0 + c01 * d1
                            K[e, r, 2 * b + 1] += c10 * d0 + c11 * d1
        if want_k:
            for a in range(na):
                for b in range(a):
                    for i in range(2):
                        for j in range(2):
                            K[e, 2 * a + i, 2 * b + j] = K[e, 2 * b + j, 2 * a + i]
    return E, R, K, Rg, jmin


@njit(cache=True)
def scatter_add(blocks, pos, data):
    """``data[pos[e, a, b]] += blocks[e, a, b]`` for ``pos >= 0`` (precomputed CSR positions)."""
    data[:] = 0.0
    for e in range(blocks.shape[0]):
        for a in range(blocks.shape[1]):
            for b in range(blocks.shape[2]):
                p = pos[e, a, b]
                if p >= 0:
                    data[p] += blocks[e, a, b]


@njit(cache=True)
def scatter_vec(blocks, dofs, out):
    out[:] = 0.0
    for e in range(blocks.shape[0]):
        for a in range(blocks.shape[1]):
            d = dofs[e, a]
            if d >= 0:
                out[d] += blocks[e, a]


@njit(cache=True, parallel=True)
def element_dr_dg(u_el, hx, hy, g_el, gfac_el, mu_el, lam_el, dNr, wq):
    """``dR/dg_f`` per element at fixed ``u``: with ``Pbar = (1+g) P(F/(1+g))``,
    ``dPbar/dg = P(Fe) - A(Fe) : Fe`` and ``g = gfac g_f`` in each layer."""
    n_el = u_el.shape[0]
    na = dNr.shape[1]
    R = np.zeros((n_el, 2 * na))
    for e in prange(n_el):
        dN = _gradients(dNr, hx[e], hy[e])
        detj = 0.25 * hx[e] * hy[e]
        g, mu, lam = g_el[e], mu_el[e], lam_el[e]
        F = np.empty((2, 2))
        s = 1.0 + g
        for q in range(wq.size):
            _deformation_into(F, dN, u_el[e], q)
            Fe = F / s
            P = piola_grown(F, g, mu, lam) / s  # = P(Fe)
            A = moduli_grown(F, g, mu, lam)  # = A(Fe)
            wt = wq[q] * detj * gfac_el[e]
            for i in range(2):
                for a in range(2):
                    d = P[i, a]
                    for j in range(2):
                        for b in range(2):
                            d -= A[i, a, j, b] * Fe[j, b]
                    for n in range(na):
                        R[e, 2 * n + i] += wt * d * dN[q, n, a]
    return R
