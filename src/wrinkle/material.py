"""Compressible log-J neo-Hookean material with isotropic in-plane growth (plane strain).

Energy per unit grown area (2-D invariants), with the paper's typo ``-2 ln J`` corrected to
``-mu ln J`` so that the grown state is stress free::

    W(Fe) = mu/2 (I1 - 2) - mu ln J + lambda/2 (ln J)^2,   lambda = 2 mu nu / (1 - 2 nu)

Growth ``F = Fe Fg`` with ``Fg = (1 + g) I``; augmented energy ``Wbar(F) = (1+g)^2 W(F/(1+g))``
so that ``dWbar/dF = (1 + g) P(Fe)`` and ``d2Wbar/dF2 = A(Fe)``::

    P_iA   = mu Fe_iA + (lambda ln J - mu) Finv_Ai
    A_iAjB = mu d_ij d_AB + lambda Finv_Ai Finv_Bj + (mu - lambda ln J) Finv_Aj Finv_Bi

This module is the single source of the material law: the analytic (Stroh) code and the FE
kernels both call these numba functions. Index layout: ``F[i, A]`` (spatial i, material A);
``A[i, A, j, B]``.

Example
-------
>>> import numpy as np
>>> from wrinkle.material import lame_lambda, piola_grown
>>> P = piola_grown(np.eye(2) * 1.1, 0.1, 1.0, lame_lambda(1.0, 0.3))   # pure growth
>>> bool(np.allclose(P, 0.0))
True
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def lame_lambda(mu: float, nu: float) -> float:
    """Plane-strain Lame constant ``lambda = 2 mu nu / (1 - 2 nu)``; ``nu`` in (-1, 0.5)."""
    if not (-1.0 < nu < 0.5):
        raise ValueError(f"nu must lie in (-1, 0.5), got {nu}")
    if not mu > 0.0:
        raise ValueError(f"mu must be positive, got {mu}")
    return 2.0 * mu * nu / (1.0 - 2.0 * nu)


@njit(cache=True)
def energy(Fe, mu, lam):
    """``W(Fe)`` per unit grown area; ``Fe`` is 2x2. Returns +inf if ``det Fe <= 0``."""
    J = Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0]
    if J <= 0.0:
        return np.inf
    I1 = Fe[0, 0] ** 2 + Fe[0, 1] ** 2 + Fe[1, 0] ** 2 + Fe[1, 1] ** 2
    lnJ = np.log(J)
    return 0.5 * mu * (I1 - 2.0) - mu * lnJ + 0.5 * lam * lnJ * lnJ


@njit(cache=True)
def inverse2(F):
    """Inverse of a 2x2 matrix (no checks)."""
    J = F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]
    out = np.empty((2, 2))
    out[0, 0] = F[1, 1] / J
    out[1, 1] = F[0, 0] / J
    out[0, 1] = -F[0, 1] / J
    out[1, 0] = -F[1, 0] / J
    return out


@njit(cache=True)
def piola(Fe, mu, lam):
    """First Piola stress ``P = dW/dFe`` (2x2, indices ``[i, A]``)."""
    J = Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0]
    Finv = inverse2(Fe)
    coef = lam * np.log(J) - mu
    P = np.empty((2, 2))
    for i in range(2):
        for a in range(2):
            P[i, a] = mu * Fe[i, a] + coef * Finv[a, i]
    return P


@njit(cache=True)
def _moduli_into(Finv, mu, lam, d, A):
    """``A_iAjB = mu d_ij d_AB + lam Finv_Ai Finv_Bj + d Finv_Aj Finv_Bi`` into ``A``, with
    ``d = mu - lam ln J`` (``Finv`` indexable as ``Finv[a][i]``)."""
    for i in range(2):
        for a in range(2):
            for j in range(2):
                for b in range(2):
                    A[i, a, j, b] = (
                        (mu if (i == j and a == b) else 0.0)
                        + lam * Finv[a][i] * Finv[b][j]
                        + d * Finv[a][j] * Finv[b][i]
                    )


@njit(cache=True)
def moduli(Fe, mu, lam):
    """Incremental moduli ``A_iAjB = d2W/dFe_iA dFe_jB`` (2x2x2x2)."""
    J = Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0]
    Finv = inverse2(Fe)
    A = np.empty((2, 2, 2, 2))
    _moduli_into(Finv, mu, lam, mu - lam * np.log(J), A)
    return A


@njit(cache=True)
def energy_grown(F, g, mu, lam):
    """Augmented energy ``Wbar(F) = (1+g)^2 W(F/(1+g))`` per unit reference (ungrown) area."""
    s = 1.0 + g
    return s * s * energy(F / s, mu, lam)


@njit(cache=True)
def piola_grown(F, g, mu, lam):
    """``dWbar/dF = (1+g) P(F/(1+g))``."""
    s = 1.0 + g
    return s * piola(F / s, mu, lam)


@njit(cache=True)
def moduli_grown(F, g, mu, lam):
    """``d2Wbar/dF2 = A(F/(1+g))``."""
    return moduli(F / (1.0 + g), mu, lam)


@njit(cache=True)
def grown_law_into(F, g, mu, lam, P, A, want_moduli):
    """:func:`energy_grown`, :func:`piola_grown` into ``P`` and (if ``want_moduli``)
    :func:`moduli_grown` into ``A`` at once, with no allocation (the element kernels call it
    at every Gauss point); the same operations in the same order, so the same numbers.
    Returns ``Wbar(F)``, +inf (``P``, ``A`` untouched) if ``det F <= 0``."""
    s = 1.0 + g
    f00 = F[0, 0] / s
    f01 = F[0, 1] / s
    f10 = F[1, 0] / s
    f11 = F[1, 1] / s
    J = f00 * f11 - f01 * f10
    if J <= 0.0:
        return np.inf
    lnJ = np.log(J)
    I1 = f00**2 + f01**2 + f10**2 + f11**2
    W = s * s * (0.5 * mu * (I1 - 2.0) - mu * lnJ + 0.5 * lam * lnJ * lnJ)
    # Finv[a, i] as h[a][i]
    h = ((f11 / J, -f01 / J), (-f10 / J, f00 / J))
    fe = ((f00, f01), (f10, f11))
    coef = lam * lnJ - mu
    for i in range(2):
        for a in range(2):
            P[i, a] = s * (mu * fe[i][a] + coef * h[a][i])
    if want_moduli:
        _moduli_into(h, mu, lam, mu - lam * lnJ, A)
    return W


@njit(cache=True)
def moduli_diagonal(a, b, mu, lam):
    """Non-zero moduli of :func:`moduli` at ``Fe = diag(a, b)``, as
    ``(A1111, A2121, A1212, A2222, A1122, A2112)`` (= ``Q11, Q22, T11, T22, R12, R21`` of the
    Stroh form). Same law as :func:`moduli`, written out for the hot analytic loop."""
    lnJ = math.log(a * b)
    d = mu - lam * lnJ
    c = lam + d
    return (mu + c / (a * a), mu, mu, mu + c / (b * b), lam / (a * b), d / (a * b))


# --- higher derivatives (weakly nonlinear analysis) -----------------------------------------
# Flattened index alpha = 2 i + A for F[i, A]. With H_alpha = Finv[A, i] = d ln J / dF_alpha and
# dH_(i,A)/dF_(k,C) = -H_(k,A) H_(i,C), the derivatives of
# W = mu/2 F:F - mu G + lam/2 G^2 (G = ln J) are sums of products of H (see the docstrings).


@njit(cache=True)
def _hflat(Fe):
    Finv = inverse2(Fe)
    H = np.empty((2, 2))
    for i in range(2):
        for a in range(2):
            H[i, a] = Finv[a, i]
    return H


@njit(cache=True)
def moduli3(Fe, mu, lam):
    """Third derivatives ``B_abc = d3W/dFe_a dFe_b dFe_c`` (flattened, 4x4x4)::

    B = lam (D_ac H_b + H_a D_bc + H_c D_ab) + (lam G - mu) D2_abc,
    D_ab = -H_(j,A) H_(i,B),  D2_abc = H_(k,A) H_(j,C) H_(i,B) + H_(j,A) H_(k,B) H_(i,C)
    for a = (i,A), b = (j,B), c = (k,C).
    """
    H = _hflat(Fe)
    G = math.log(Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0])
    B = np.empty((4, 4, 4))
    for i in range(2):
        for A in range(2):
            for j in range(2):
                for Bb in range(2):
                    for k in range(2):
                        for C in range(2):
                            Dac = -H[k, A] * H[i, C]
                            Dbc = -H[k, Bb] * H[j, C]
                            Dab = -H[j, A] * H[i, Bb]
                            D2 = H[k, A] * H[j, C] * H[i, Bb] + H[j, A] * H[k, Bb] * H[i, C]
                            B[2 * i + A, 2 * j + Bb, 2 * k + C] = (
                                lam * (Dac * H[j, Bb] + H[i, A] * Dbc + H[k, C] * Dab)
                                + (lam * G - mu) * D2
                            )
    return B


@njit(cache=True)
def moduli4(Fe, mu, lam):
    """Fourth derivatives ``C_abcd`` (flattened, 4x4x4x4): the derivative of :func:`moduli3`
    with ``dD_ab/dF_c = D2_abc``, ``dD2_abc/dF_d = D3_abcd`` (six products of four H)."""
    H = _hflat(Fe)
    G = math.log(Fe[0, 0] * Fe[1, 1] - Fe[0, 1] * Fe[1, 0])
    C4 = np.empty((4, 4, 4, 4))
    for i in range(2):
        for A in range(2):
            for j in range(2):
                for Bb in range(2):
                    for k in range(2):
                        for C in range(2):
                            for l in range(2):
                                for D in range(2):
                                    Ha, Hb, Hc, Hd = H[i, A], H[j, Bb], H[k, C], H[l, D]
                                    Dab = -H[j, A] * H[i, Bb]
                                    Dac = -H[k, A] * H[i, C]
                                    Dad = -H[l, A] * H[i, D]
                                    Dbc = -H[k, Bb] * H[j, C]
                                    Dbd = -H[l, Bb] * H[j, D]
                                    Dcd = -H[l, C] * H[k, D]
                                    D2abc = (
                                        H[k, A] * H[j, C] * H[i, Bb] + H[j, A] * H[k, Bb] * H[i, C]
                                    )
                                    D2abd = (
                                        H[l, A] * H[j, D] * H[i, Bb] + H[j, A] * H[l, Bb] * H[i, D]
                                    )
                                    D2acd = (
                                        H[l, A] * H[k, D] * H[i, C] + H[k, A] * H[l, C] * H[i, D]
                                    )
                                    D2bcd = (
                                        H[l, Bb] * H[k, D] * H[j, C] + H[k, Bb] * H[l, C] * H[j, D]
                                    )
                                    D3 = -(
                                        H[l, A] * H[k, D] * H[j, C] * H[i, Bb]
                                        + H[k, A] * H[l, C] * H[j, D] * H[i, Bb]
                                        + H[k, A] * H[j, C] * H[l, Bb] * H[i, D]
                                        + H[l, A] * H[j, D] * H[k, Bb] * H[i, C]
                                        + H[j, A] * H[l, Bb] * H[k, D] * H[i, C]
                                        + H[j, A] * H[k, Bb] * H[l, C] * H[i, D]
                                    )
                                    C4[2 * i + A, 2 * j + Bb, 2 * k + C, 2 * l + D] = (
                                        lam * (D2acd * Hb + Dac * Dbd + Dad * Dbc + Ha * D2bcd)
                                        + lam * (Dcd * Dab + Hc * D2abd)
                                        + lam * Hd * D2abc
                                        + (lam * G - mu) * D3
                                    )
    return C4


@njit(cache=True)
def moduli3_grown(F, g, mu, lam):
    """``d3Wbar/dF3 = W'''(F/(1+g)) / (1+g)`` (flattened)."""
    return moduli3(F / (1.0 + g), mu, lam) / (1.0 + g)


@njit(cache=True)
def moduli4_grown(F, g, mu, lam):
    """``d4Wbar/dF4 = W''''(F/(1+g)) / (1+g)^2`` (flattened)."""
    return moduli4(F / (1.0 + g), mu, lam) / (1.0 + g) ** 2


@njit(cache=True)
def grown_batch(F, g, mu, lam):
    """``Wbar``, ``dWbar/dF`` (flattened 4) and ``d2Wbar/dF2`` (4x4) at many points.

    ``F`` is ``(N, 2, 2)``; ``g, mu, lam`` are ``(N,)``. Returns ``(W (N,), P (N, 4),
    A (N, 4, 4))``; ``W = inf`` where ``det F <= 0``. The pointwise kernel of the nonlinear
    strip and FE models.
    """
    n = F.shape[0]
    W = np.empty(n)
    P = np.empty((n, 4))
    A = np.empty((n, 4, 4))
    for m in range(n):
        W[m] = energy_grown(F[m], g[m], mu[m], lam[m])
        Pm = piola_grown(F[m], g[m], mu[m], lam[m])
        Am = moduli_grown(F[m], g[m], mu[m], lam[m])
        for i in range(2):
            for a in range(2):
                P[m, 2 * i + a] = Pm[i, a]
                for j in range(2):
                    for b in range(2):
                        A[m, 2 * i + a, 2 * j + b] = Am[i, a, j, b]
    return W, P, A
