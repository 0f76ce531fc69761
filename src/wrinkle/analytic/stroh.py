r"""Exact bifurcation condition of the growing bilayer in a confluent-safe Stroh form.

Normal modes ``u = v(X2) exp(i k X1)`` of the homogeneous pre-state reduce, with ``y = k X2``
and ``z = [v; t/k]`` (``t_i = A_i2jB u_j,B``), to ``z' = N z``; with ``D = diag(i, 1, i, 1)``
the system is real. For the diagonal pre-state ``Fe = diag(a, b)`` the moduli have
``Q = diag(Q11, Q22)``, ``T = diag(T11, T22)``, ``R = [[0, R12], [R21, 0]]`` and the exponents
``p`` (solutions ``exp(p y)``) are the roots of the biquadratic
``T11 T22 p^4 + (r^2 - T11 Q22 - T22 Q11) p^2 + Q11 Q22 = 0`` with ``r = R12 + R21``; for the
neo-Hookean law it factorises exactly into ``p1^2 = Q22/T11 = 1`` and ``p2^2 = Q11/T22``.

The (real) mode vector is a cubic polynomial in ``p``::

    Phi(p) = [p r,  Q11 - p^2 T11,  R21 Q11 + p^2 T11 R12,  p (T22 Q11 - R12 r) - p^3 T22 T11]

(displacements w1, w2 then tractions s1, s2). Instead of the eigenvector pair
``{Phi(p1), Phi(p2)}``, which collapses when ``p1 = p2`` (unstrained substrate at ``r_g = 0``:
the isotropic Stroh degeneracy with secular ``y e^y`` solutions), each layer uses the Newton
basis ``{f(p1), f[p1, p2]}`` of divided differences, which is exact and smooth through the
confluence. In the film the upward-growing modes are referenced at the top and the decaying ones
at the interface, so every entry of the 6x6 matrix is bounded by one for any ``kh_f``:

    rows 0-3: continuity of [w; s] at the interface  (film minus substrate)
    rows 4-5: traction-free top  s(kh_f) = 0

``det`` of the row/column-equilibrated matrix is :func:`bifurcation_det`. Its zeros are exactly
the bifurcation points (no poles: no impedance is inverted); at ``kh_f = 0`` it reduces to the
Biot condition of the substrate times a non-zero film factor.

All lengths are in units of ``h_f``; moduli in units of ``mu_f`` (film ``mu = 1``, substrate
``mu = r_m = mu_s/mu_f``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wrinkle.material import moduli_diagonal
from wrinkle.prestate import vertical_elastic_stretch


@njit(cache=True)
def layer_coefficients(g, mu, lam):
    """Stroh coefficients of a layer grown by ``g``: returns
    ``(Q11, Q22, T11, T22, R12, R21, p1sq, p2sq)``, moduli from :func:`wrinkle.material.moduli`.
    """
    b = vertical_elastic_stretch(g, mu, lam)
    Q11, Q22, T11, T22, R12, R21 = moduli_diagonal(1.0 / (1.0 + g), b, mu, lam)
    # neo-Hookean factorisation (exact identity r^2 = (T11 - T22)(Q22 - Q11), tested)
    return Q11, Q22, T11, T22, R12, R21, Q22 / T11, Q11 / T22


@njit(cache=True)
def _phi_coeffs(Q11, T11, T22, R12, R21):
    """Coefficient vectors ``Phi0..Phi3`` (rows) of ``Phi(p) = sum_n p^n Phi_n``."""
    r = R12 + R21
    C = np.zeros((4, 4))
    C[0, 1] = Q11
    C[0, 2] = R21 * Q11
    C[1, 0] = r
    C[1, 3] = T22 * Q11 - R12 * r
    C[2, 1] = -T11
    C[2, 2] = T11 * R12
    C[3, 3] = -T22 * T11
    return C


@njit(cache=True)
def _phi(C, p, out):
    for m in range(4):
        out[m] = C[0, m] + p * (C[1, m] + p * (C[2, m] + p * C[3, m]))


@njit(cache=True)
def _phi_dd(C, p1, p2, sgn, out):
    """Divided difference over ``{p1, p2}`` of ``p -> Phi(sgn p)`` (exact, confluence-safe)."""
    s1 = p1 + p2
    s2 = p1 * p1 + p1 * p2 + p2 * p2
    for m in range(4):
        out[m] = sgn * C[1, m] + s1 * C[2, m] + sgn * s2 * C[3, m]


@njit(cache=True)
def _phi_exp(x):
    """``expm1(x)/x`` with the removable singularity at 0."""
    if abs(x) < 1e-8:
        return 1.0 + 0.5 * x
    return math.expm1(x) / x


@njit(cache=True)
def _equilibrate(M):
    """Scale rows, then columns, to unit max-norm (positive factors keep the sign of det)."""
    n = M.shape[0]
    for i in range(n):
        s = 0.0
        for j in range(n):
            s = max(s, abs(M[i, j]))
        if s > 0.0:
            for j in range(n):
                M[i, j] /= s
    for j in range(n):
        s = 0.0
        for i in range(n):
            s = max(s, abs(M[i, j]))
        if s > 0.0:
            for i in range(n):
                M[i, j] /= s


@njit(cache=True)
def _film_columns(M, Cf, pf1, pf2, h, c0, top):
    """The four film columns ``c0..c0+3``: interface rows 0-3, traction-free top rows
    ``top, top+1``. Upward-growing modes are referenced at the top, decaying ones at the
    interface, so every entry is bounded by one."""
    v = np.empty(4)
    w = np.empty(4)
    e1 = math.exp(-pf1 * h)
    e2 = math.exp(-pf2 * h)
    dde = -h * e1 * _phi_exp(-(pf2 - pf1) * h)  # (e2 - e1)/(pf2 - pf1)
    _phi(Cf, pf1, v)
    _phi_dd(Cf, pf1, pf2, 1.0, w)
    for m in range(4):
        M[m, c0] = e1 * v[m]
        M[m, c0 + 1] = e2 * w[m] + dde * v[m]
    for m in range(2):
        M[top + m, c0] = v[2 + m]
        M[top + m, c0 + 1] = w[2 + m]
    _phi(Cf, -pf1, v)
    _phi_dd(Cf, pf1, pf2, -1.0, w)
    for m in range(4):
        M[m, c0 + 2] = v[m]
        M[m, c0 + 3] = w[m]
    for m in range(2):
        M[top + m, c0 + 2] = e1 * v[2 + m]
        M[top + m, c0 + 3] = e2 * w[2 + m] + dde * v[2 + m]


@njit(cache=True)
def bifurcation_matrix(gf, kh, r_m, r_g, lam_f, lam_s):
    """Equilibrated 6x6 matrix whose determinant vanishes at bifurcation (see module doc).

    Returns a zero matrix's NaN-filled version if a layer has lost strong ellipticity
    (``p^2 <= 0``), which the callers turn into a specific error.
    """
    M = np.zeros((6, 6))
    Qf11, Qf22, Tf11, Tf22, Rf12, Rf21, pf1sq, pf2sq = layer_coefficients(gf, 1.0, lam_f)
    Qs11, Qs22, Ts11, Ts22, Rs12, Rs21, ps1sq, ps2sq = layer_coefficients(r_g * gf, r_m, lam_s)
    if pf1sq <= 0.0 or pf2sq <= 0.0 or ps1sq <= 0.0 or ps2sq <= 0.0:
        M[:, :] = np.nan
        return M
    pf1 = math.sqrt(pf1sq)
    pf2 = math.sqrt(pf2sq)
    ps1 = math.sqrt(ps1sq)
    ps2 = math.sqrt(ps2sq)
    Cf = _phi_coeffs(Qf11, Tf11, Tf22, Rf12, Rf21)
    Cs = _phi_coeffs(Qs11, Ts11, Ts22, Rs12, Rs21)
    v = np.empty(4)
    w = np.empty(4)
    # substrate: decaying modes exp(p y), p > 0, y < 0 (evaluated at y = 0)
    _phi(Cs, ps1, v)
    _phi_dd(Cs, ps1, ps2, 1.0, w)
    for m in range(4):
        M[m, 0] = -v[m]
        M[m, 1] = -w[m]
    _film_columns(M, Cf, pf1, pf2, kh, 2, 4)
    _equilibrate(M)
    return M


@njit(cache=True)
def det_inplace(M):
    """Determinant by Gaussian elimination with partial pivoting (overwrites ``M``)."""
    n = M.shape[0]
    det = 1.0
    for k in range(n):
        piv = k
        big = abs(M[k, k])
        for i in range(k + 1, n):
            if abs(M[i, k]) > big:
                big = abs(M[i, k])
                piv = i
        if big == 0.0:
            return 0.0
        if piv != k:
            for j in range(n):
                M[k, j], M[piv, j] = M[piv, j], M[k, j]
            det = -det
        pk = M[k, k]
        det *= pk
        for i in range(k + 1, n):
            f = M[i, k] / pk
            if f != 0.0:
                for j in range(k + 1, n):
                    M[i, j] -= f * M[k, j]
    return det


@njit(cache=True)
def bifurcation_det(gf, kh, r_m, r_g, lam_f, lam_s):
    """``f(g_f, r_m, r_g, kh_f)``: det of :func:`bifurcation_matrix` (NaN if not elliptic)."""
    M = bifurcation_matrix(gf, kh, r_m, r_g, lam_f, lam_s)
    if np.isnan(M[0, 0]):
        return np.nan
    return det_inplace(M)


@njit(cache=True)
def biot_det(gs, mu, lam):
    """Biot condition of a traction-free half-space grown by ``gs``: ``det`` of the traction
    part of its decaying Newton basis (``kh_f -> 0`` limit of :func:`bifurcation_det`)."""
    Q11, Q22, T11, T22, R12, R21, p1sq, p2sq = layer_coefficients(gs, mu, lam)
    if p1sq <= 0.0 or p2sq <= 0.0:
        return np.nan
    p1 = math.sqrt(p1sq)
    p2 = math.sqrt(p2sq)
    C = _phi_coeffs(Q11, T11, T22, R12, R21)
    v = np.empty(4)
    w = np.empty(4)
    _phi(C, p1, v)
    _phi_dd(C, p1, p2, 1.0, w)
    nv = max(abs(v[2]), abs(v[3]))
    nw = max(abs(w[2]), abs(w[3]))
    if nv == 0.0 or nw == 0.0:
        # a basis vector with no traction is itself a traction-free mode: det = 0 (exactly
        # met at nu = 0, where R12 = 0, at the Biot point itself)
        return 0.0
    return (v[2] * w[3] - v[3] * w[2]) / (nv * nw)


@njit(cache=True)
def finite_depth_matrix(gf, kh, kd, r_m, r_g, lam_f, lam_s):
    """8x8 condition for a substrate of finite depth ``d`` (``kd = k d``) whose bottom has
    ``u2 = 0`` and ``t1 = 0`` (the FE model's sliding bottom); film as in
    :func:`bifurcation_matrix`. Substrate modes decaying downwards are referenced at the
    interface, those decaying upwards at the bottom, so all entries stay bounded.

    rows 0-3: interface continuity; 4-5: traction-free top; 6: u2 = 0, 7: s1 = 0 at the bottom.
    columns 0-1: substrate exp(p y); 2-3: substrate exp(-p (y + kd)); 4-7: film as before.
    """
    M = np.zeros((8, 8))
    Qf11, Qf22, Tf11, Tf22, Rf12, Rf21, pf1sq, pf2sq = layer_coefficients(gf, 1.0, lam_f)
    Qs11, Qs22, Ts11, Ts22, Rs12, Rs21, ps1sq, ps2sq = layer_coefficients(r_g * gf, r_m, lam_s)
    if pf1sq <= 0.0 or pf2sq <= 0.0 or ps1sq <= 0.0 or ps2sq <= 0.0:
        M[:, :] = np.nan
        return M
    pf1, pf2 = math.sqrt(pf1sq), math.sqrt(pf2sq)
    ps1, ps2 = math.sqrt(ps1sq), math.sqrt(ps2sq)
    Cf = _phi_coeffs(Qf11, Tf11, Tf22, Rf12, Rf21)
    Cs = _phi_coeffs(Qs11, Ts11, Ts22, Rs12, Rs21)
    v = np.empty(4)
    w = np.empty(4)
    # substrate, downward-decaying modes exp(p y): value 1 at the interface
    es1, es2 = math.exp(-ps1 * kd), math.exp(-ps2 * kd)
    ddes = -kd * es1 * _phi_exp(-(ps2 - ps1) * kd)
    _phi(Cs, ps1, v)
    _phi_dd(Cs, ps1, ps2, 1.0, w)
    for m in range(4):
        M[m, 0] = -v[m]
        M[m, 1] = -w[m]
    # at the bottom y = -kd these are exp(-p kd) Phi(p)
    M[6, 0] = es1 * v[1]
    M[7, 0] = es1 * v[2]
    M[6, 1] = es2 * w[1] + ddes * v[1]
    M[7, 1] = es2 * w[2] + ddes * v[2]
    # substrate, upward-decaying modes exp(-p (y + kd)): value 1 at the bottom
    _phi(Cs, -ps1, v)
    _phi_dd(Cs, ps1, ps2, -1.0, w)
    for m in range(4):
        M[m, 2] = -es1 * v[m]
        M[m, 3] = -(es2 * w[m] + ddes * v[m])
    M[6, 2] = v[1]
    M[7, 2] = v[2]
    M[6, 3] = w[1]
    M[7, 3] = w[2]
    _film_columns(M, Cf, pf1, pf2, kh, 4, 4)
    _equilibrate(M)
    return M


@njit(cache=True)
def finite_depth_det(gf, kh, kd, r_m, r_g, lam_f, lam_s):
    """Determinant of :func:`finite_depth_matrix` (NaN if a layer is not elliptic)."""
    M = finite_depth_matrix(gf, kh, kd, r_m, r_g, lam_f, lam_s)
    if np.isnan(M[0, 0]):
        return np.nan
    return det_inplace(M)
